#include "report/report_inputs.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/input_error.h"
#include "io/campaign_file.h"
#include "mc/cases_csv.h"
#include "mc/runner.h"

namespace esv {

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot read " + what);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "", "not valid JSON: " + std::string(e.what()));
  }
}

std::string string_field(const nlohmann::json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j.at(key).is_string()) return j.at(key).get<std::string>();
  return {};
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
    for (const auto& f : files) {
      std::ifstream in(f);
      const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
      if (auto src = string_field(j, "source_file"); !src.empty()) return {src, "counterexample"};
    }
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
  if (!in.summary.is_object() || !in.summary.contains("statistics") ||
      !in.summary.at("statistics").is_object())
    throw InputError(summary.string(), "statistics", "missing: not a summary written by esv run");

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
    throw InputError(in.campaign_file, "name",
                     "is \"" + in.spec.name + "\" but " + summary.string() + " is of campaign \"" +
                         name + "\"");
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
    if (!st.contains("worst_cases") || !st.at("worst_cases").is_array() ||
        st.at("worst_cases").empty())
      throw InputError((fs::path(in.dir) / "summary.json").string(), "worst_cases",
                       "empty: no simulated case to trace (all outside the assumptions?)");
    id = st.at("worst_cases").at(0).at("id").get<long long>();
  }
  const auto it = std::find_if(in.rows.begin(), in.rows.end(),
                               [id](const CaseResult& r) { return r.id == id; });
  if (it == in.rows.end())
    throw InputError(csv, "--case", "no row for case " + std::to_string(id));
  if (it->status == CaseStatus::OutsideAssumptions)
    throw InputError(csv, "--case",
                     "case " + std::to_string(id) + " is outside the assumptions: no envelope");
  return *it;
}

}  // namespace esv
