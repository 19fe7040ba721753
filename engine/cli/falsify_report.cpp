#include "cli/falsify_report.h"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli/report_script.h"
#include "core/delay_profile.h"
#include "core/input_error.h"
#include "core/input_file.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "report/case_trajectory.h"
#include "results/counterexample.h"
#include "results/json_file.h"
#include "results/json_number.h"

namespace esv::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json_file(const fs::path& path) {
  require_regular_file(path.string());
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "missing (not a falsify folder)");
  try {
    return parse_json_input(in, path.string());
  } catch (const json::exception& e) {
    throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

// The campaign that made the folder: --campaign, else DIR/campaign.toml (the copy `esv falsify`
// leaves), else falsify.json's campaign_file (relative to where falsify ran).
std::string campaign_of(const fs::path& dir, const json& j, const std::string& override_file) {
  if (!override_file.empty()) return override_file;
  if (fs::exists(dir / "campaign.toml")) return (dir / "campaign.toml").string();
  if (j.contains("campaign_file") && j["campaign_file"].is_string())
    return j["campaign_file"].get<std::string>();
  throw InputError((dir / "falsify.json").string(), "campaign_file",
                   "names no campaign file and DIR/campaign.toml is missing (use --campaign)");
}

// ΔD(t) of c over the last `window` seconds of the horizon, 4,000 points.
void write_delay_csv(const fs::path& path, const CampaignContext& ctx, const Case& c,
                     double window) {
  const LoopSpec& loop = ctx.loop;
  DelayProfile delay(c.delay, loop.rho, loop.dwell_step > 0 ? loop.dwell_step : loop.dt, loop.file);
  std::ofstream out(path, std::ios::trunc);
  out << "# Delta D(t) of case " << c.id << " over the last " << fmt::format("{:.6g}", window)
      << " s; rho = " << fmt::format("{:.17g}", loop.rho) << "\n";
  out << "t,delta_D\n";
  constexpr int kPoints = 4000;
  const double t0 = loop.horizon - window;
  for (int k = 0; k <= kPoints; ++k) {
    const double t = t0 + window * k / kPoints;
    out << fmt::format("{:.17g},{:.17g}\n", t, delay(t));
  }
  if (!out) throw InputError(path.string(), "", "cannot write");
}

struct TraceRequest {
  std::string label, objective, method, file;
};

// Field `key` of object `j` (at `where` in `file`) of the JSON type the report reads: a
// hand-edited falsify.json gets one line naming the file and the field, not a json exception.
using TypeTest = bool (json::*)() const noexcept;
const json& need(const json& j, const std::string& where, const std::string& key, TypeTest is,
                 const char* type, const fs::path& file) {
  const std::string field = where.empty() ? key : where + "." + key;
  if (!j.is_object() || !j.contains(key))
    throw InputError(file.string(), field, std::string("missing (expected ") + type + ")");
  if (!(j[key].*is)())
    throw InputError(file.string(), field,
                     std::string("must be ") + type + ", got " + j[key].type_name());
  return j[key];
}

// A counterexample file named by falsify.json: a plain file name inside the folder.
std::string case_file(const json& j, const std::string& where, const fs::path& file) {
  const std::string name =
      need(j, where, "counterexample", &json::is_string, "a file name", file).get<std::string>();
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw InputError(file.string(), where + ".counterexample",
                     "must name a file in the folder, got \"" + name + "\"");
  return name;
}

// What the report traces: each objective's search best and the paper's cases.
std::vector<TraceRequest> trace_requests(const json& j, const fs::path& file) {
  std::vector<TraceRequest> wanted;
  const json& objectives = need(j, "", "objectives", &json::is_array, "an array", file);
  for (std::size_t k = 0; k < objectives.size(); ++k) {
    const std::string where = fmt::format("objectives[{}]", k);
    const json& jo = objectives[k];
    if (!jo.is_object()) throw InputError(file.string(), where, "must be an object");
    const std::string name =
        need(jo, where, "objective", &json::is_string, "a string", file).get<std::string>();
    if (jo.contains("search")) {
      const json& search = need(jo, where, "search", &json::is_object, "an object", file);
      if (search.contains("counterexample"))
        wanted.push_back(
            {name + "_search", name, "search", case_file(search, where + ".search", file)});
    }
  }
  for (const char* paper : {"paper", "paper_centred"})
    if (j.contains(paper)) {
      const json& jp = need(j, "", paper, &json::is_object, "an object", file);
      if (jp.contains("counterexample"))
        wanted.push_back({paper, "", paper, case_file(jp, paper, file)});
    }
  return wanted;
}

}  // namespace

int report_falsify_folder(const FalsifyReportOptions& o) {
  const fs::path dir(o.dir);
  const fs::path file = dir / "falsify.json";
  const json j = read_json_file(file);
  if (!j.is_object())
    throw InputError(file.string(), "", std::string("must be a JSON object, got ") + j.type_name());
  if (need(j, "", "format", &json::is_string, "a string", file) != "esv-falsify-1")
    throw InputError(file.string(), "format", "not an esv falsify file (expected esv-falsify-1)");
  const std::string campaign_file = campaign_of(dir, j, o.campaign);
  CampaignSpec spec = load_campaign(campaign_file);
  const std::string made_by =
      need(j, "", "campaign", &json::is_string, "a string", file).get<std::string>();
  if (spec.name != made_by)
    throw InputError(
        campaign_file, "name",
        "campaign '" + spec.name + "' did not make this folder (falsify.json: '" + made_by + "')");
  const double horizon = need(j, "", "horizon", &json::is_number, "a number", file).get<double>();
  if (!(horizon > 0) || !std::isfinite(horizon))
    throw InputError(file.string(), "horizon",
                     fmt::format("must be finite and > 0, got {}", horizon));
  spec.simulation.horizon = horizon;
  const CampaignContext ctx = prepare_campaign(spec);
  const std::vector<TraceRequest> wanted = trace_requests(j, file);

  const fs::path out_dir = dir / "report";
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir.string(), "", "cannot create: " + ec.message());

  std::vector<Counterexample> cases;
  for (const TraceRequest& r : wanted)
    cases.push_back(read_counterexample((dir / r.file).string()));

  json traces = json::array();
  const double zoom_half = std::max(1.0, 8.0 * ctx.guarantee.epsilon);
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const TraceRequest& r = wanted[k];
    const Counterexample& cx = cases[k];
    const CaseTrajectory tr = trace_case(ctx, cx.drawn, o.buckets, cx.worst_time, zoom_half);
    const std::string stem = "falsify_" + r.label;
    write_trajectory_csv((out_dir / (stem + "_trajectory.csv")).string(), tr);
    write_zoom_csv((out_dir / (stem + "_zoom.csv")).string(), tr);
    // ΔD over the end of the horizon: eight dither periods, or three of the case's slowest ΔD
    // period (a switching pattern, a multisine's beat), so that its shape shows.
    const double window = std::min(
        ctx.loop.horizon, std::max(8.0 * ctx.loop.epsilon, 3.0 * slowest_period(cx.drawn.delay)));
    write_delay_csv(out_dir / (stem + "_delay.csv"), ctx, cx.drawn, window);
    traces.push_back({{"label", r.label},
                      {"objective", r.objective},
                      {"method", r.method},
                      {"counterexample", r.file},
                      {"id", cx.drawn.id},
                      {"tag", cx.drawn.tag},
                      {"delay_kind", to_string(cx.drawn.delay.kind)},
                      {"trajectory_csv", stem + "_trajectory.csv"},
                      {"zoom_csv", stem + "_zoom.csv"},
                      {"zoom_steps", tr.zoom_t.size()},
                      {"delay_csv", stem + "_delay.csv"},
                      {"delay_window", window},
                      {"bucket_width", tr.horizon / std::max<std::size_t>(1, tr.buckets.size())},
                      {"diverged", tr.diverged},
                      // The saved row against this re-simulation: the replay must agree.
                      {"worst_ratio_saved", json_number(cx.worst_ratio)},
                      {"worst_ratio_replayed", json_number(tr.worst_ratio)},
                      {"worst_ratio_half_step", json_number(tr.worst_ratio_half_step)},
                      {"half_step_run", tr.half_step_run},
                      {"halving_tail_max", json_numbers(tr.halving_tail_max)}});
  }
  json data = {{"format", "esv-falsify-report-1"},
               {"campaign", spec.name},
               {"campaign_file", campaign_file},
               {"D_M", estimator_start(ctx.loop)},
               {"rho", ctx.loop.rho},
               {"dt", ctx.loop.dt},
               {"traces", traces}};
  {
    std::ofstream out(out_dir / "falsify_data.json", std::ios::trunc);
    out << data.dump(2) << '\n';
    if (!out) throw InputError((out_dir / "falsify_data.json").string(), "", "cannot write");
  }

  const fs::path script = fs::path(o.report_script).parent_path() / "report_falsify.py";
  return run_report_script(script.string(), o.dir, o.format, o.python);
}

int report_outside_folder(const FalsifyReportOptions& o) {
  // Nothing to re-simulate: outside.json holds every figure the page shows.
  read_json_file(fs::path(o.dir) / "outside.json");  // a readable file, or one line and exit 2
  const fs::path script = fs::path(o.report_script).parent_path() / "report_falsify.py";
  return run_report_script(script.string(), o.dir, o.format, o.python);
}

}  // namespace esv::cli
