// `esv report DIR [--format md|html] [--campaign FILE] [--case ID] [--python PATH]`: the report of
// a results folder written by `esv run`. The C++ side re-simulates the traced case (default: the
// largest envelope ratio) with its envelope, reruns the extreme cases at half the step, and writes
// DIR/report/report_data.json and a trajectory CSV; scripts/report.py (matplotlib, Agg) then draws
// the plots into DIR/report/ and writes DIR/report.md or DIR/report.html.
// Exit status: 0 written, 2 bad input (missing folder or file, unusable campaign, plotting failed).
// A map folder of `esv map` (DIR/map.json) is drawn by scripts/report_map.py (cli/map_report.h),
// a falsify folder of `esv falsify` (DIR/falsify.json) by scripts/report_falsify.py
// (cli/falsify_report.h).
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/child_process.h"
#include "cli/commands.h"
#include "cli/falsify_report.h"
#include "cli/map_report.h"
#include "cli/path_option.h"
#include "cli/report_script.h"
#include "core/input_error.h"
#include "judge/evaluate_case.h"
#include "report/case_trajectory.h"
#include "report/report_data.h"
#include "report/report_inputs.h"
#include "results/folder_lock.h"

namespace esv::cli {

namespace fs = std::filesystem;

namespace {

struct ReportCommandOptions {
  std::string dir;
  std::string format = "md";
  std::string campaign;
  long long case_id = -1;
  std::string python;
  int buckets = 3000;
};

// scripts/report.py: $ESV_REPORT_SCRIPT, else the first scripts/report.py in a folder above the
// executable (build/release/esv -> repo root), else next to this source file's repository.
std::string find_report_script() {
  if (const char* env = std::getenv("ESV_REPORT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  for (fs::path p = fs::read_symlink("/proc/self/exe", ec).parent_path(); !ec && !p.empty();
       p = p.parent_path()) {
    if (fs::exists(p / "scripts" / "report.py")) return (p / "scripts" / "report.py").string();
    if (p == p.root_path()) break;
  }
  const fs::path here = fs::path(__FILE__).parent_path().parent_path().parent_path();
  if (fs::exists(here / "scripts" / "report.py")) return (here / "scripts" / "report.py").string();
  throw InputError("scripts/report.py", "", "plotting script not found; set ESV_REPORT_SCRIPT");
}

void write_json(const fs::path& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw InputError(path.string(), "", "cannot write");
}

// The report of the folder o.dir, by what it holds: a map, a search beyond the assumptions, a
// falsify search or a run.
void report_folder(const ReportCommandOptions& o, int& exit_status) {
  // The report reads the rows and writes DIR/report/: not while a run still writes them.
  std::optional<FolderLock> lock;
  std::error_code query;
  if (fs::is_directory(o.dir, query)) lock.emplace(FolderLock::acquire(o.dir, "dir"));
  if (fs::exists(fs::path(o.dir) / "map.json")) {  // a map folder (`esv map`)
    exit_status = report_map_folder(o.dir, o.format, o.python, find_report_script());
    return;
  }
  if (fs::exists(fs::path(o.dir) / "outside.json")) {  // `esv falsify --outside`
    exit_status = report_outside_folder(
        {o.dir, o.format, o.python, o.campaign, find_report_script(), o.buckets});
    return;
  }
  if (fs::exists(fs::path(o.dir) / "falsify.json")) {  // a falsify folder (`esv falsify`)
    exit_status = report_falsify_folder(
        {o.dir, o.format, o.python, o.campaign, find_report_script(), o.buckets});
    return;
  }
  const ReportInputs in = load_report_inputs(o.dir, o.campaign);
  const CampaignContext ctx = prepare_campaign(in.spec);
  const CaseResult& traced = case_to_trace(in, o.case_id);
  const std::string script = find_report_script();
  const std::string python = python_interpreter(o.python);
  if (access(python.c_str(), X_OK) != 0)
    throw InputError(python, "--python", "not an executable Python (set --python or ESV_PYTHON)");

  const fs::path out_dir = fs::path(o.dir) / "report";
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir.string(), "", "cannot create: " + ec.message());

  // Zoom: 8 dither periods either side of the worst time (at least 1 s).
  const double zoom_half = std::max(1.0, 8.0 * ctx.guarantee.epsilon);
  const CaseTrajectory tr = trace_case(ctx, traced.drawn, o.buckets, traced.worst_time, zoom_half);
  const std::string stem = "trajectory_case_" + std::to_string(tr.id);
  write_trajectory_csv((out_dir / (stem + ".csv")).string(), tr);
  write_zoom_csv((out_dir / (stem + "_zoom.csv")).string(), tr);
  const auto reruns = rerun_extremes_at_half_step(ctx, in, tr.id);
  write_json(out_dir / "report_data.json", report_data_json(in, ctx, traced, tr, stem, reruns));

  std::string why;
  const int rc = run_child_process({python, script, o.dir, "--format", o.format}, why);
  const fs::path written = fs::path(o.dir) / ("report." + o.format);
  // Status 2: the script refused an input file on its one line, naming the file and the field.
  if (rc == 2) {
    exit_status = 2;
    return;
  }
  if (rc != 0 || !fs::exists(written)) {
    fmt::print(stderr, "esv: error: {}: plotting failed ({} {} {})\n", written.string(), python,
               script,
               rc < 0 ? "could not start: " + why : fmt::format("exited with status {}", rc));
    exit_status = 2;
    return;
  }
  fmt::print("report: {}\n", written.string());
  exit_status = 0;
}

}  // namespace

void add_report_command(CLI::App& app, int& exit_status) {
  auto opt = std::make_shared<ReportCommandOptions>();
  auto* cmd = app.add_subcommand("report",
                                 "Report (Markdown or HTML, with plots) of a results "
                                 "folder written by `esv run`, `esv map` or `esv falsify`");
  cmd->add_option("dir", opt->dir, "results folder (summary.json, cases.csv)")
      ->required()
      ->check(results_path_check());
  cmd->add_option("--format", opt->format, "md or html")->check(CLI::IsMember({"md", "html"}));
  cmd->add_option("--campaign", opt->campaign,
                  "campaign file of the run (default: DIR/campaign.toml, summary.json's "
                  "campaign_file, a counterexample's source_file)");
  cmd->add_option("--case", opt->case_id, "case to trace (default: largest envelope ratio)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--python", opt->python,
                  "Python with matplotlib (default: $ESV_PYTHON, else /usr/bin/python3)");
  cmd->add_option("--buckets", opt->buckets, "time buckets of the trajectory plot")
      ->check(CLI::Range(10, 1000000));
  cmd->callback([opt, &exit_status] {
    // A hand-edited file that the readers' own checks let through is still bad input: one line.
    try {
      report_folder(*opt, exit_status);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(opt->dir, "", std::string("malformed results file: ") + e.what());
    }
  });
}

}  // namespace esv::cli
