#include "mc/work_limits.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "core/delay_profile.h"
#include "core/input_error.h"
#include "results/cases_csv.h"
#include "sim/work_estimate.h"

namespace esv {

namespace {

std::string bytes_text(double b) {
  if (!std::isfinite(b)) return "unbounded";
  if (b >= 1024.0 * 1024 * 1024) return fmt::format("{:.3g} GiB", b / (1024.0 * 1024 * 1024));
  if (b >= 1024.0 * 1024) return fmt::format("{:.3g} MiB", b / (1024.0 * 1024));
  return fmt::format("{:.3g} KiB", b / 1024.0);
}

constexpr const char* kLift = "; change it or pass --allow-large (README: Limits)";

// The key whose value sets the step: the file's dt or steps_per_period, or ε itself.
const char* step_key(const LoopSpec& loop) {
  return loop.kind == LoopKind::SampledSquare ? "algorithm.epsilon" : "simulation.dt";
}

// One case's work with the jumps of its ΔD (sim/work_estimate.h): each jump splits a step.
struct CaseWork {
  CaseWorkEstimate w;
  double jumps = 0;                         // ΔD's jumps over the horizon
  const DelayProfileSpec* delay = nullptr;  // the ΔD they come from (none: not counted)
};

CaseWork case_work(const LoopSpec& loop, const DelayProfileSpec* delay) {
  CaseWork c;
  c.w = estimate_case_work(loop);
  c.delay = delay;
  if (delay) {
    const double step = loop.dwell_step > 0                    ? loop.dwell_step
                        : loop.kind == LoopKind::SampledSquare ? sample_period(loop)
                                                               : loop.dt;
    c.jumps = delay_jumps(*delay, loop.horizon, step);
    c.w.steps += c.jumps;
  }
  return c;
}

// A ΔD that cannot be evaluated over the horizon is bad input, whatever --allow-large says.
void check_delay(const LoopSpec& loop, const DelayProfileSpec* delay) {
  if (delay) check_delay_resolution(*delay, loop.horizon, loop.file, "simulation.delay.");
}

void enforce_case(const LoopSpec& loop, const CaseWork& c, const std::string& at = "") {
  const CaseWorkEstimate& w = c.w;
  if (!(w.steps <= kWorkLimits.steps_per_case) && c.delay && c.jumps > w.steps - c.jumps)
    throw InputError(
        loop.file, std::string("simulation.delay.") + delay_rate_key(*c.delay),
        fmt::format("{}the {} delay profile jumps {:.3g} times over the horizon of {:.3g} s, "
                    "each a step: {:.3g} steps per case, above the limit of {:.3g} (a slower "
                    "delay profile or a shorter horizon){}",
                    at, to_string(c.delay->kind), c.jumps, loop.horizon, w.steps,
                    kWorkLimits.steps_per_case, kLift));
  if (!(w.steps <= kWorkLimits.steps_per_case))
    throw InputError(
        loop.file, "simulation.horizon",
        fmt::format("{}{:.3g} s at a step of {:.3g} s is {:.3g} steps per case, above "
                    "the limit of {:.3g} (horizon or {}){}",
                    at, loop.horizon,
                    loop.kind == LoopKind::SampledSquare ? sample_period(loop) : loop.dt, w.steps,
                    kWorkLimits.steps_per_case, step_key(loop), kLift));
  const double history = w.history_bytes + w.outputs_bytes;
  if (!(history <= kWorkLimits.history_bytes))
    throw InputError(
        loop.file, step_key(loop),
        fmt::format("{}the delay history at this step needs {} per case, above the "
                    "limit of {}{}",
                    at, bytes_text(history), bytes_text(kWorkLimits.history_bytes), kLift));
}

// The audited cases' recordings: a whole trajectory each (continuous loops only).
void enforce_recording(const CampaignSpec& spec, const LoopSpec& loop, const CaseWorkEstimate& w) {
  if (spec.checks.audit_fraction > 0 && loop.kind == LoopKind::ContinuousSine &&
      !(w.recording_bytes <= kWorkLimits.recording_bytes))
    throw InputError(
        spec.source_file, "checks.audit_fraction",
        fmt::format("an audited case records its whole trajectory: {} per case, above "
                    "the limit of {} (audit_fraction = 0, or a shorter horizon){}",
                    bytes_text(w.recording_bytes), bytes_text(kWorkLimits.recording_bytes), kLift));
}

}  // namespace

std::int64_t default_trajectory_stride(const LoopSpec& loop) {
  const CaseWorkEstimate w = estimate_case_work(loop);
  const double fit = std::ceil(w.steps * w.csv_row_bytes / kDefaultTrajectoryBytes);
  // Beyond 1e9 the steps themselves are refused (enforce_case); the cap keeps the cast defined.
  return std::isfinite(fit) ? static_cast<std::int64_t>(std::clamp(fit, 1.0, 1e9)) : 1000000000;
}

void enforce_simulate_limits(const LoopSpec& loop, std::int64_t stride, bool audit,
                             bool allow_large, const DelayProfileSpec* delay) {
  check_delay(loop, delay);
  if (allow_large) return;
  const CaseWork c = case_work(loop, delay);
  const CaseWorkEstimate& w = c.w;
  enforce_case(loop, c);
  if (audit && !(2 * w.steps <= kWorkLimits.steps_per_case))
    throw InputError(loop.file, "--audit",
                     fmt::format("the dt/2 rerun takes {:.3g} steps, above the limit of {:.3g}{}",
                                 2 * w.steps, kWorkLimits.steps_per_case, kLift));
  const double rows = std::ceil(w.steps / static_cast<double>(std::max<std::int64_t>(1, stride)));
  const double bytes = rows * w.csv_row_bytes;
  if (!(bytes <= kWorkLimits.trajectory_bytes)) {
    const double fit = std::ceil(w.steps * w.csv_row_bytes / kWorkLimits.trajectory_bytes);
    throw InputError(loop.file, "simulation.stride",
                     fmt::format("trajectory.csv would take about {} at stride {}, above the limit "
                                 "of {}: a stride of {:.0f} or more fits (--stride){}",
                                 bytes_text(bytes), stride,
                                 bytes_text(kWorkLimits.trajectory_bytes), fit, kLift));
  }
}

void enforce_run_limits(const CampaignSpec& spec, const LoopSpec& loop, std::int64_t cases,
                        bool allow_large) {
  const DelayProfileSpec* delay = &spec.simulation.delay;
  check_delay(loop, delay);
  if (allow_large) return;
  const CaseWork c = case_work(loop, delay);
  const CaseWorkEstimate& w = c.w;
  enforce_case(loop, c);
  const double ids = static_cast<double>(cases);
  if (ids > kWorkLimits.cases_per_run)
    throw InputError(spec.source_file, "sampling.cases",
                     fmt::format("{} cases in one run, above the limit of {:.3g} (split the range "
                                 "with --cases A:B){}",
                                 cases, kWorkLimits.cases_per_run, kLift));
  enforce_recording(spec, loop, w);
  const double audit_share = loop.kind == LoopKind::ContinuousSine ? spec.checks.audit_fraction : 0;
  const double total = ids * w.steps * (1.0 + 2.0 * audit_share);  // a dt/2 rerun: twice the steps
  if (!(total <= kWorkLimits.case_steps_per_run))
    throw InputError(spec.source_file, "sampling.cases",
                     fmt::format("{} cases of {:.3g} steps are {:.3g} case-steps, above the limit "
                                 "of {:.3g} (fewer cases, --cases A:B, a shorter horizon or a "
                                 "coarser step){}",
                                 cases, w.steps, total, kWorkLimits.case_steps_per_run, kLift));
  const int n = loop.n;
  const std::string header = cases_csv_header(n);
  const double columns = 1.0 + static_cast<double>(std::count(header.begin(), header.end(), ','));
  const double csv = ids * columns * 24.0;
  if (!(csv <= kWorkLimits.results_bytes))
    throw InputError(spec.source_file, "sampling.cases",
                     fmt::format("cases.csv would take about {}, above the limit of {}{}",
                                 bytes_text(csv), bytes_text(kWorkLimits.results_bytes), kLift));
}

void enforce_search_limits(const CampaignSpec& spec, const LoopSpec& loop, double simulations,
                           const SearchCost& cost, bool allow_large) {
  const DelayProfileSpec* delay = &spec.simulation.delay;
  check_delay(loop, delay);
  if (allow_large) return;
  const CaseWork c = case_work(loop, delay);
  enforce_case(loop, c);
  if (!(simulations <= kWorkLimits.cases_per_run))
    throw InputError(
        "<command line>", cost.key,
        fmt::format("{} are {:.3g} simulations, above the limit of {:.3g} ({}){}", cost.product,
                    simulations, kWorkLimits.cases_per_run, cost.reduce, kLift));
  enforce_recording(spec, loop, c.w);
  const double audit_share = loop.kind == LoopKind::ContinuousSine ? spec.checks.audit_fraction : 0;
  const double total = simulations * c.w.steps * (1.0 + 2.0 * audit_share);
  if (!(total <= kWorkLimits.case_steps_per_run))
    throw InputError("<command line>", cost.key,
                     fmt::format("{} are {:.3g} simulations of {:.3g} steps, {:.3g} case-steps, "
                                 "above the limit of {:.3g} ({}, a shorter --horizon or a coarser "
                                 "step){}",
                                 cost.product, simulations, c.w.steps, total,
                                 kWorkLimits.case_steps_per_run, cost.reduce, kLift));
}

void enforce_map_limits(const std::string& file, const std::vector<const LoopSpec*>& loops,
                        const std::vector<std::string>& at, std::int64_t cases,
                        std::int64_t search_per_point, bool allow_large,
                        const DelayProfileSpec* delay) {
  for (const LoopSpec* loop : loops) check_delay(*loop, delay);
  if (allow_large) return;
  // The sampled cases with the dt/2 rerun of the worst (twice the steps), and the search's
  // simulations apart: a refusal names the option whose cost is above the limit.
  double sampled = 0.0, searched = 0.0;
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const CaseWork c = case_work(*loops[k], delay);
    enforce_case(*loops[k], c, at[k] + ": ");
    sampled += (static_cast<double>(cases) + 2.0) * c.w.steps;
    searched += static_cast<double>(search_per_point) * c.w.steps;
  }
  const double ids = static_cast<double>(cases) * static_cast<double>(loops.size());
  if (ids > kWorkLimits.cases_per_run)
    throw InputError(file, "--cases",
                     fmt::format("{} points x {} cases are {:.3g} cases, above the limit of {:.3g} "
                                 "(fewer points or cases){}",
                                 loops.size(), cases, ids, kWorkLimits.cases_per_run, kLift));
  if (!(sampled <= kWorkLimits.case_steps_per_run))
    throw InputError(
        file, "--cases",
        fmt::format("{} points x {} cases are {:.3g} case-steps, above the limit of "
                    "{:.3g} (fewer points or cases, a shorter --horizon, or a grid "
                    "that avoids the smallest epsilon){}",
                    loops.size(), cases, sampled, kWorkLimits.case_steps_per_run, kLift));
  if (!(sampled + searched <= kWorkLimits.case_steps_per_run))
    throw InputError(
        file, "--search",
        fmt::format("{} points x {} search simulations and the sampled cases are {:.3g} "
                    "case-steps, above the limit of {:.3g} (a smaller --search budget, fewer "
                    "points, or a shorter --horizon){}",
                    loops.size(), search_per_point, sampled + searched,
                    kWorkLimits.case_steps_per_run, kLift));
}

}  // namespace esv
