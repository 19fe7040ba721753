#include "report/report_inputs.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <utility>

#include "core/input_error.h"
#include "core/input_file.h"
#include "io/campaign_file.h"
#include "mc/runner.h"
#include "results/cases_csv.h"
#include "results/json_file.h"

namespace esv {

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& path, const std::string& what) {
  require_regular_file(path.string());
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot read " + what);
  try {
    return parse_json_input(in, path.string());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "", "not valid JSON: " + std::string(e.what()));
  }
}

std::string string_field(const nlohmann::json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j.at(key).is_string())
    return j.at(key).get<std::string>();
  return {};
}

// What this side reads of a hand-editable summary.json (scripts/report.py checks the rest):
// the text fields that find the campaign and the ids of worst_cases.
void check_summary(const nlohmann::json& s, const std::string& path) {
  if (!s.is_object()) throw InputError(path, "", "must be a JSON object");
  if (!s.contains("statistics") || !s.at("statistics").is_object())
    throw InputError(path, "statistics", "missing: not a summary written by esv run");
  const nlohmann::json& st = s.at("statistics");
  for (const auto& [j, where] : {std::pair{&s, ""}, std::pair{&st, "statistics."}})
    if (j->contains("campaign_file") && !j->at("campaign_file").is_string())
      throw InputError(path, std::string(where) + "campaign_file", "must be a string");
  if (st.contains("campaign") && !st.at("campaign").is_string())
    throw InputError(path, "statistics.campaign", "must be a string");
  if (!st.contains("worst_cases")) return;
  const nlohmann::json& w = st.at("worst_cases");
  if (!w.is_array()) throw InputError(path, "statistics.worst_cases", "must be an array");
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::string at = "statistics.worst_cases[" + std::to_string(k) + "]";
    if (!w[k].is_object()) throw InputError(path, at, "must be an object");
    if (!w[k].contains("id") || !w[k].at("id").is_number_integer() ||
        w[k].at("id").get<long long>() < 0)
      throw InputError(path, at + ".id", "must be a case id (an integer >= 0)");
  }
}

// A counterexample names the campaign that made it; one that cannot be read is bad input, not a
// file to pass over (it is what a run's violation left to replay).
std::string counterexample_source(const fs::path& f) {
  require_regular_file(f.string());
  std::ifstream in(f);
  nlohmann::json j;
  try {
    j = parse_json_input(in, f.string());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(f.string(), "", "not valid JSON: " + std::string(e.what()));
  }
  if (!j.is_object()) throw InputError(f.string(), "", "must be a JSON object");
  if (j.contains("source_file") && !j.at("source_file").is_string())
    throw InputError(f.string(), "source_file", "must be a string");
  return string_field(j, "source_file");
}

// Steps 2-4 of the search (see the header); empty when nothing names a campaign file.
std::pair<std::string, std::string> find_campaign(const fs::path& dir, const nlohmann::json& s) {
  if (fs::exists(dir / "campaign.toml")) return {(dir / "campaign.toml").string(), "campaign.toml"};
  for (const auto* j : {&s, s.contains("statistics") ? &s.at("statistics") : &s})
    if (auto f = string_field(*j, "campaign_file"); !f.empty()) return {f, "summary.json"};
  std::error_code ec;
  const fs::path cx = dir / "counterexamples";
  if (fs::is_directory(cx, ec)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(cx, ec))
      if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
      if (auto src = counterexample_source(f); !src.empty()) return {src, "counterexample"};
  }
  return {};
}

}  // namespace

ReportInputs load_report_inputs(const std::string& dir, const std::string& campaign_override) {
  ReportInputs in;
  in.dir = dir;
  const fs::path d(dir);
  std::error_code ec;
  if (!fs::is_directory(d, ec)) throw InputError(dir, "DIR", "no such results folder");
  const fs::path summary = d / "summary.json", csv = d / "cases.csv";
  if (!fs::exists(summary))
    throw InputError(summary.string(), "", "missing (run `esv run` into this folder first)");
  if (!fs::exists(csv))
    throw InputError(csv.string(), "", "missing (run `esv run` into this folder first)");
  in.summary = read_json(summary, "summary.json");
  check_summary(in.summary, summary.string());

  if (!campaign_override.empty()) {
    in.campaign_file = campaign_override;
    in.campaign_found = "--campaign";
  } else {
    std::tie(in.campaign_file, in.campaign_found) = find_campaign(d, in.summary);
    if (in.campaign_file.empty())
      throw InputError(summary.string(), "campaign_file",
                       "does not name the campaign file that produced it; pass --campaign FILE");
  }
  if (!fs::exists(in.campaign_file))
    throw InputError(in.campaign_file, "",
                     "campaign file (found via " + in.campaign_found + ") does not exist");
  in.spec = load_campaign(in.campaign_file);
  in.n = campaign_dimension(in.spec);
  const auto& st = in.summary.at("statistics");
  const std::string name = string_field(st, "campaign");
  if (!name.empty() && name != in.spec.name)
    throw InputError(
        in.campaign_file, "name",
        "is \"" + in.spec.name + "\" but " + summary.string() + " is of campaign \"" + name + "\"");
  CasesFile f = read_cases_csv(csv.string(), in.n);
  in.torn_tail = f.torn_tail;
  in.rows = std::move(f.rows);
  std::stable_sort(in.rows.begin(), in.rows.end(),
                   [](const CaseResult& a, const CaseResult& b) { return a.id < b.id; });
  if (in.rows.empty()) throw InputError(csv.string(), "", "holds no case");
  return in;
}

const CaseResult& case_to_trace(const ReportInputs& in, long long requested) {
  const std::string csv = (fs::path(in.dir) / "cases.csv").string();
  long long id = requested;
  if (id < 0) {
    const auto& st = in.summary.at("statistics");
    if (!st.contains("worst_cases") || st.at("worst_cases").empty())
      throw InputError((fs::path(in.dir) / "summary.json").string(), "worst_cases",
                       "empty: no simulated case to trace (all outside the assumptions?)");
    id = st.at("worst_cases").at(0).at("id").get<long long>();
  }
  const auto it = std::find_if(in.rows.begin(), in.rows.end(),
                               [id](const CaseResult& r) { return r.id == id; });
  if (it == in.rows.end()) throw InputError(csv, "--case", "no row for case " + std::to_string(id));
  if (it->status == CaseStatus::OutsideAssumptions)
    throw InputError(csv, "--case",
                     "case " + std::to_string(id) + " is outside the assumptions: no envelope");
  return *it;
}

}  // namespace esv
