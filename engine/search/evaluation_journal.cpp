#include "search/evaluation_journal.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/input_error.h"
#include "results/json_file.h"
#include "results/json_number.h"

namespace esv {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "esv-falsify-journal-1";

// json_number's inverse: null -> NaN, "inf"/"-inf" -> ±inf.
double to_double(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  return NAN;
}

std::vector<double> to_doubles(const json& j) {
  std::vector<double> v;
  for (const json& x : j) v.push_back(to_double(x));
  return v;
}

// A line of the journal; a line that is not JSON reads as null (a torn last line).
json parse_line(const std::string& line, const std::string& path) {
  try {
    return parse_json_input(line, path);
  } catch (const json::exception&) {
    return nullptr;
  }
}

}  // namespace

json evaluation_to_json(const Evaluation& e) {
  const CaseResult& r = e.result;
  json status = json::array();
  for (AmplitudeStatus s : r.amplitude_status) status.push_back(to_string(s));
  json values = json::array();
  for (double v : e.values) values.push_back(json_number(v));
  return {{"id", r.id},
          {"status", to_string(r.status)},
          {"worst_ratio", json_number(r.worst_ratio)},
          {"worst_coordinate", r.worst_coordinate},
          {"worst_time", json_number(r.worst_time)},
          {"worst_theta_ratio", json_number(r.worst_theta_ratio)},
          {"min_margin", json_number(r.min_margin)},
          {"tail_max", json_numbers(r.tail_max)},
          {"omega", json_numbers(r.omega)},
          {"tail_bound", json_numbers(r.tail_bound)},
          {"refined_ub", json_numbers(r.refined_ub)},
          {"conservatism", json_numbers(r.conservatism)},
          {"conservatism_refined", json_numbers(r.conservatism_refined)},
          {"decay_rate", json_numbers(r.decay_rate)},
          {"delta", json_numbers(r.delta)},
          {"amplitude", json_numbers(r.amplitude)},
          {"refined_over_amplitude", json_numbers(r.refined_over_amplitude)},
          {"omega_over_amplitude", json_numbers(r.omega_over_amplitude)},
          {"amplitude_status", status},
          {"audit_error", json_number(r.audit_error)},
          {"note", r.note},
          {"envelope_after_first_window", json_number(e.envelope_after_first_window)},
          {"values", values}};
}

Evaluation evaluation_from_json(const json& j, const Case& drawn) {
  Evaluation e;
  CaseResult& r = e.result;
  r.id = j.at("id").get<std::int64_t>();
  r.drawn = drawn;
  r.status = parse_case_status(j.at("status").get<std::string>()).value();
  r.worst_ratio = to_double(j.at("worst_ratio"));
  r.worst_coordinate = j.at("worst_coordinate").get<int>();
  r.worst_time = to_double(j.at("worst_time"));
  r.worst_theta_ratio = to_double(j.at("worst_theta_ratio"));
  r.min_margin = to_double(j.at("min_margin"));
  r.tail_max = to_doubles(j.at("tail_max"));
  r.omega = to_doubles(j.at("omega"));
  r.tail_bound = to_doubles(j.at("tail_bound"));
  r.refined_ub = to_doubles(j.at("refined_ub"));
  r.conservatism = to_doubles(j.at("conservatism"));
  r.conservatism_refined = to_doubles(j.at("conservatism_refined"));
  r.decay_rate = to_doubles(j.at("decay_rate"));
  r.delta = to_doubles(j.at("delta"));
  r.amplitude = to_doubles(j.at("amplitude"));
  r.refined_over_amplitude = to_doubles(j.at("refined_over_amplitude"));
  r.omega_over_amplitude = to_doubles(j.at("omega_over_amplitude"));
  for (const json& s : j.at("amplitude_status")) {
    AmplitudeStatus st = AmplitudeStatus::None;
    if (!parse_amplitude_status(s.get<std::string>(), st))
      throw std::invalid_argument("amplitude_status");
    r.amplitude_status.push_back(st);
  }
  r.audit_error = to_double(j.at("audit_error"));
  r.note = j.at("note").get<std::string>();
  e.envelope_after_first_window = to_double(j.at("envelope_after_first_window"));
  const json& v = j.at("values");
  if (!v.is_array() || v.size() != 4) throw std::invalid_argument("values");
  for (int k = 0; k < 4; ++k) e.values[k] = to_double(v[static_cast<std::size_t>(k)]);
  return e;
}

EvaluationJournal::EvaluationJournal(const std::string& path, const std::string& identity,
                                     bool resume)
    : path_(path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, kept;
  if (resume && in && std::getline(in, line)) {
    const json head = parse_line(line, path);
    if (!head.is_object() || head.value("format", "") != kFormat)
      throw InputError(path, "--resume", "not a journal of esv falsify");
    if (head.value("identity", "") != identity)
      throw InputError(path, "--resume",
                       "made by another search (" + head.value("identity", std::string("?")) +
                           "); resume with the same campaign and options, or pass --force");
    kept = line + '\n';
    // Complete lines only: the last may be cut by a kill.
    while (std::getline(in, line) && !in.eof()) {
      json b = parse_line(line, path);
      if (!b.is_object() || !b.contains("evaluations")) break;
      chunks_.push_back(std::move(b));
      kept += line + '\n';
    }
  }
  in.close();
  // Rewritten with what it keeps (a torn last line goes), then appended to.
  out_ = std::fopen(path.c_str(), "wb");
  if (!out_) throw InputError(path, "--out", "cannot write the journal");
  if (kept.empty()) kept = json{{"format", kFormat}, {"identity", identity}}.dump() + '\n';
  if (std::fputs(kept.c_str(), out_) < 0 || std::fflush(out_) != 0)
    throw InputError(path, "--out", "cannot write the journal");
}

EvaluationJournal::~EvaluationJournal() {
  if (out_) std::fclose(out_);
}

std::vector<Evaluation> EvaluationJournal::chunk(
    const std::vector<Case>& cases, const std::function<std::vector<Evaluation>()>& simulate) {
  const std::size_t b = next_++;
  if (b < chunks_.size()) {
    const json& evals = chunks_[b].at("evaluations");
    std::vector<Evaluation> out;
    try {
      if (!evals.is_array() || evals.size() != cases.size())
        throw std::invalid_argument("chunk size");
      for (std::size_t k = 0; k < cases.size(); ++k) {
        if (evals[k].at("id").get<std::int64_t>() != cases[k].id)
          throw std::invalid_argument("case id");
        out.push_back(evaluation_from_json(evals[k], cases[k]));
      }
    } catch (const std::exception& e) {
      throw InputError(path_, "--resume",
                       "chunk " + std::to_string(b) + " does not match the search (" + e.what() +
                           "): an edited journal; pass --force to start again");
    }
    replayed_ += static_cast<std::int64_t>(out.size());
    return out;
  }
  chunks_.clear();  // past the journal's end: every later chunk is new
  next_ = 0;
  std::vector<Evaluation> evals = simulate();
  json line = {{"evaluations", json::array()}};
  for (const Evaluation& e : evals) line["evaluations"].push_back(evaluation_to_json(e));
  const std::string text = line.dump() + '\n';
  if (std::fputs(text.c_str(), out_) < 0 || std::fflush(out_) != 0)
    throw InputError(path_, "--out", "cannot write the journal");
  return evals;
}

}  // namespace esv
