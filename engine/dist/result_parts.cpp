#include "dist/result_parts.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>

#include "core/input_error.h"
#include "mc/summary.h"
#include "results/atomic_file.h"
#include "results/cases_csv.h"

namespace esv {

namespace fs = std::filesystem;

namespace {

bool is_rank_dir(const fs::directory_entry& e) {
  const std::string name = e.path().filename().string();
  return e.is_directory() && name.rfind("rank-", 0) == 0 && name.size() > 5 &&
         std::all_of(name.begin() + 5, name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<fs::path> rank_dirs(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (is_rank_dir(e)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  write_file_atomically(path, text, "output.dir");
}

}  // namespace

std::string rank_part_dir(const std::string& dir, int rank) {
  return (fs::path(dir) / ("rank-" + std::to_string(rank))).string();
}

std::vector<std::string> result_parts(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& p : rank_dirs(dir))
    if (fs::exists(p / "cases.csv")) out.push_back(p.string());
  if (fs::exists(fs::path(dir) / "cases.csv")) out.push_back(dir);
  return out;
}

void prepare_parts_folder(const std::string& dir, bool resume, bool force) {
  if (resume) return;
  const fs::path d(dir);
  const auto parts = rank_dirs(d);
  const bool merged = fs::exists(d / "cases.csv");
  if (!force) {
    if (merged || !parts.empty())
      throw InputError(merged ? (d / "cases.csv").string() : parts.front().string(), "output.dir",
                       "results already exist; use --resume to continue or --force to replace");
    return;
  }
  // Each removal checked on its own: a query's error code (is_directory on a folder that does not
  // exist yet sets ENOENT) is no failure to remove anything.
  auto remove = [&](const fs::path& p, bool all) {
    std::error_code ec;
    if (all)
      fs::remove_all(p, ec);
    else
      fs::remove(p, ec);
    if (ec)
      throw InputError(p.string(), "--force", "cannot remove the old results: " + ec.message());
  };
  for (const auto& p : parts) remove(p, true);
  for (const char* f : {"cases.csv", "summary.json"}) remove(d / f, false);
  std::error_code query;
  if (fs::is_directory(d / "counterexamples", query))
    for (const auto& e : fs::directory_iterator(d / "counterexamples")) remove(e.path(), false);
}

std::set<std::int64_t> done_ids(const CampaignSpec& spec, const std::vector<std::string>& parts) {
  const int n = campaign_dimension(spec);
  const RowSetIdentity identity = identity_of(spec);
  std::set<std::int64_t> ids;
  for (const auto& p : parts) {
    const std::string csv = (fs::path(p) / "cases.csv").string();
    const CasesFile f = read_cases_csv(csv, n);
    if (f.valid_bytes > 0) require_identity(f, identity, csv, "--resume");
    for (const auto& r : f.rows) ids.insert(r.id);
  }
  return ids;
}

nlohmann::json merge_parts(const CampaignSpec& spec, const std::string& dir, CaseRange range,
                           const nlohmann::json& run, const SummaryOptions& options) {
  const int n = campaign_dimension(spec);
  const fs::path d(dir);
  const RowSetIdentity identity = identity_of(spec);
  std::vector<CaseResult> rows;
  for (const auto& p : result_parts(dir)) {
    const std::string part = (fs::path(p) / "cases.csv").string();
    CasesFile f = read_cases_csv(part, n);
    if (f.valid_bytes > 0) require_identity(f, identity, part, "--resume");
    for (auto& r : f.rows) rows.push_back(std::move(r));
  }
  rows = canonical_rows(std::move(rows), n);  // throws if one id has two different rows

  const fs::path csv = d / "cases.csv";
  replace_file_atomically(
      csv,
      [&](const std::string& tmp) {
        auto writer = CasesCsvWriter::open_new(tmp, n, identity);
        for (const auto& r : rows) writer.write(r);
      },
      "output.dir");

  const fs::path cx = d / "counterexamples";
  fs::create_directories(cx);
  for (const auto& p : rank_dirs(d)) {
    if (!fs::is_directory(p / "counterexamples")) continue;
    for (const auto& e : fs::directory_iterator(p / "counterexamples"))
      if (e.is_regular_file())
        fs::copy_file(e.path(), cx / e.path().filename(), fs::copy_options::overwrite_existing);
  }

  std::int64_t in_range = 0;
  for (const auto& r : rows) in_range += r.id >= range.begin && r.id < range.end;
  nlohmann::json summary;
  summary["statistics"] = summarise_cases(spec, std::move(rows), n, options);
  summary["complete"] = in_range == range.end - range.begin;
  summary["range"] = {range.begin, range.end};
  summary["identity"] = {{"campaign_hash", identity.campaign},
                         {"seed", identity.seed},
                         {"esv_version", identity.version}};
  summary["run"] = run;
  write_text_atomically(d / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace esv
