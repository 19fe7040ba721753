#include "results/counterexample.h"

#include <fmt/core.h>

#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/delay_profile.h"
#include "core/input_error.h"
#include "core/input_file.h"
#include "results/atomic_file.h"
#include "results/json_file.h"
#include "results/json_number.h"

namespace esv {

namespace {
using nlohmann::json;

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (double x : v) a.push_back(x);
  return a;
}
// Whole numbers: nlohmann's get<> would truncate 1.5 to 1 and wrap -1 to 2^64 - 1.
std::int64_t read_integer(const json& j, const std::string& path, const std::string& key,
                          std::int64_t lo) {
  if (!j.is_number_integer() || (j.is_number_unsigned() && j.get<std::uint64_t>() > INT64_MAX) ||
      j.get<std::int64_t>() < lo)
    throw InputError(path, key, fmt::format("must be a whole number >= {}, got {}", lo, j.dump()));
  return j.get<std::int64_t>();
}
std::uint64_t read_seed(const json& j, const std::string& path, const std::string& key) {
  if (!j.is_number_unsigned())
    throw InputError(path, key, "must be a whole number >= 0, got " + j.dump());
  return j.get<std::uint64_t>();
}

Eigen::VectorXd read_vec(const json& j) {
  Eigen::VectorXd v(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) v(i) = j[i].get<double>();
  return v;
}
}  // namespace

nlohmann::json case_json(const Case& c) {
  json H = json::array();
  for (int i = 0; i < c.H.rows(); ++i) H.push_back(vec(c.H.row(i).transpose()));
  const auto& d = c.delay;
  return {{"tag", c.tag},
          {"theta_star", vec(c.theta_star)},
          {"Q_star", c.Q_star},
          {"H", H},
          {"theta_hat0", vec(c.theta_hat0)},
          {"delay",
           {{"kind", to_string(d.kind)},
            {"amplitude", d.amplitude},
            {"nu", d.nu},
            {"phi", d.phi},
            {"min_dwell", d.min_dwell},
            {"max_dwell", d.max_dwell},
            {"levels", d.levels == SwitchingLevels::Interval ? "interval" : "extremes"},
            {"seed", d.seed},
            {"coefficients", d.coefficients},
            {"frequencies", d.frequencies},
            {"phases", d.phases},
            {"period", d.period},
            {"breaks", d.breaks},
            {"piece_levels", d.piece_levels}}}};
}

std::string write_counterexample(const std::string& dir, const CampaignSpec& spec, double epsilon,
                                 const CaseResult& r) {
  json j = {{"format", "esv-counterexample-1"},
            {"campaign", spec.name},
            {"source_file", spec.source_file},
            {"theorem", to_string(spec.guarantee.theorem)},
            {"seed", spec.sampling.seed},
            {"id", r.id},
            {"epsilon", epsilon},
            {"horizon", spec.simulation.horizon},  // the T_end it ran to: replay uses the same
            {"case", case_json(r.drawn)},
            {"result",
             {{"status", to_string(r.status)},
              {"worst_ratio", json_number(r.worst_ratio)},
              {"worst_coordinate", r.worst_coordinate + 1},
              {"worst_time", json_number(r.worst_time)},
              {"note", r.note}}}};
  const std::string path = dir + "/case_" + std::to_string(r.id) + ".json";
  write_file_atomically(path, j.dump(2) + "\n", "output.dir");
  return path;
}

Counterexample read_counterexample(const std::string& path) {
  require_regular_file(path);
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot read counterexample file");
  Counterexample cx;
  try {
    const json j = parse_json_input(in, path);
    if (j.at("format") != "esv-counterexample-1")
      throw InputError(path, "format", "not an esv counterexample");
    cx.campaign = j.at("campaign").get<std::string>();
    cx.source_file = j.at("source_file").get<std::string>();
    cx.seed = read_seed(j.at("seed"), path, "seed");
    cx.id = read_integer(j.at("id"), path, "id", -1);
    cx.epsilon = j.at("epsilon").get<double>();
    const json& c = j.at("case");
    cx.drawn.id = cx.id;
    cx.drawn.tag = c.at("tag").get<std::string>();
    cx.drawn.theta_star = read_vec(c.at("theta_star"));
    cx.drawn.Q_star = c.at("Q_star").get<double>();
    const json& H = c.at("H");
    const auto n = static_cast<Eigen::Index>(H.size());
    cx.drawn.H.resize(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (static_cast<Eigen::Index>(H[i].size()) != n)
        throw InputError(path, "case.H", "not a square matrix");
      for (Eigen::Index k = 0; k < n; ++k) cx.drawn.H(i, k) = H[i][k].get<double>();
    }
    cx.drawn.theta_hat0 = read_vec(c.at("theta_hat0"));
    // Files of older versions have no horizon: the campaign's then.
    if (j.contains("horizon")) cx.horizon = j.at("horizon").get<double>();
    const json& d = c.at("delay");
    const std::string kind = d.at("kind").get<std::string>();
    bool known = false;
    for (auto k : {DelayProfileKind::None, DelayProfileKind::Constant, DelayProfileKind::Sine,
                   DelayProfileKind::Square, DelayProfileKind::Switching,
                   DelayProfileKind::MultiSine, DelayProfileKind::Pieces})
      if (kind == to_string(k)) {
        cx.drawn.delay.kind = k;
        known = true;
      }
    if (!known) throw InputError(path, "case.delay.kind", "unknown profile '" + kind + "'");
    cx.drawn.delay.amplitude = d.at("amplitude").get<double>();
    cx.drawn.delay.nu = d.at("nu").get<double>();
    cx.drawn.delay.phi = d.at("phi").get<double>();
    cx.drawn.delay.min_dwell = d.at("min_dwell").get<double>();
    cx.drawn.delay.max_dwell = d.at("max_dwell").get<double>();
    cx.drawn.delay.levels =
        d.at("levels") == "extremes" ? SwitchingLevels::Extremes : SwitchingLevels::Interval;
    cx.drawn.delay.seed = read_seed(d.at("seed"), path, "case.delay.seed");
    // The search's families (files of older versions have none of these keys).
    const auto list = [&d](const char* key) {
      return d.contains(key) ? d.at(key).get<std::vector<double>>() : std::vector<double>{};
    };
    cx.drawn.delay.coefficients = list("coefficients");
    cx.drawn.delay.frequencies = list("frequencies");
    cx.drawn.delay.phases = list("phases");
    cx.drawn.delay.breaks = list("breaks");
    cx.drawn.delay.piece_levels = list("piece_levels");
    if (d.contains("period")) cx.drawn.delay.period = d.at("period").get<double>();
    const json& r = j.at("result");
    const auto st = parse_case_status(r.at("status").get<std::string>());
    if (!st) throw InputError(path, "result.status", "unknown status");
    cx.status = *st;
    cx.worst_ratio = number_from_json(r.at("worst_ratio"));
    // 1-based; 0 only for a case never checked (worst_ratio null).
    const auto coordinates = static_cast<std::int64_t>(cx.drawn.theta_star.size());
    const std::int64_t coordinate =
        read_integer(r.at("worst_coordinate"), path, "result.worst_coordinate", 0);
    if (coordinate > coordinates || (coordinate == 0 && !std::isnan(cx.worst_ratio)))
      throw InputError(path, "result.worst_coordinate",
                       fmt::format("must be in [1, {}] (the coordinates of theta_star), or 0 "
                                   "with worst_ratio null, got {}",
                                   coordinates, coordinate));
    cx.worst_coordinate = static_cast<int>(coordinate) - 1;
    cx.worst_time = number_from_json(r.at("worst_time"));
    cx.note = r.at("note").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", std::string("malformed counterexample: ") + e.what());
  }
  // A ΔD too fast to evaluate over the horizon it ran to (a --horizon of the replay is checked
  // again with the loop: sim/loop_spec.h validate).
  if (cx.horizon) check_delay_resolution(cx.drawn.delay, *cx.horizon, path, "case.delay.");
  return cx;
}

}  // namespace esv
