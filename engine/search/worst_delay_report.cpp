#include "search/worst_delay_report.h"

#include <fmt/core.h>

#include <cmath>

#include "results/counterexample.h"
#include "results/json_number.h"

namespace esv {

namespace {
using nlohmann::json;

// The kernel's one period at the worst phase, for the report's figure: g_i(m*, j) per ρ on bin
// j, and ΔD*_i's mean level on each bin (units of ρ).
json kernel_json(const LinearResponse& r, const CoordinateBracket& c) {
  json g = json::array(), levels = json::array();
  const std::size_t k = c.worst.breaks.size();
  for (int j = 0; j < r.bins; ++j) {
    g.push_back(json_number(r.g(c.coordinate, c.phase, j)));
    // The level at the bin's centre.
    const double f = (j + 0.5) / r.bins;
    std::size_t q = k - 1;
    for (std::size_t p = 0; p < k; ++p)
      if (c.worst.breaks[p] <= f) q = p;
    levels.push_back(c.worst.piece_levels[q]);
  }
  return {{"bins", r.bins}, {"response_per_bin", g}, {"worst_levels", levels}};
}
// The delay block of a counterexample file (results/counterexample.h) for profile d at plant `at`.
json delay_json(const Case& at, const DelayProfileSpec& d) {
  Case c = at;
  c.delay = d;
  return case_json(c)["delay"];
}
}  // namespace

json worst_delay_json(const BilevelOutcome& b, const std::vector<std::string>& counterexamples) {
  const WorstDelayBracket& w = b.bracket;
  const LinearResponse& r = w.response;
  json coords = json::array();
  for (const CoordinateBracket& c : w.coordinates) {
    const auto i = static_cast<std::size_t>(c.coordinate);
    json j = {{"coordinate", c.coordinate + 1},
              {"lower", json_number(c.lower)},
              {"lower_source", c.judged_status == AmplitudeStatus::Converged ? "judged"
                               : c.settled                                   ? "settled"
                                                                             : "none"},
              {"judged_status", to_string(c.judged_status)},
              {"judged", json_number(c.judged)},
              {"simulated", json_number(c.simulated)},
              {"step_error", json_number(c.step_error)},
              {"settle_change", json_number(c.settle_change)},
              {"upper", json_number(c.upper)},
              {"width", json_number(c.width())},
              {"bound", json_number(c.bound)},
              {"lower_over_bound", json_number(c.lower / c.bound)},
              {"upper_over_bound", json_number(c.upper / c.bound)},
              {"base", json_number(c.base)},
              {"predicted", json_number(c.predicted)},
              {"first_order", json_number(c.first_order)},
              {"remainders",
               {{"binning", json_number(c.binning)},
                {"truncation", json_number(c.truncation)},
                {"second_order", json_number(c.second_order)}}},
              {"worst_phase_s", json_number(c.phase * r.dt)},
              {"switches_per_period", c.switches},
              {"worst_delay", delay_json(w.at, c.worst)},
              {"computed_delay", delay_json(w.at, c.computed)},
              {"periodicity_defect", json_number(r.periodicity_defect[i])},
              {"kernel", kernel_json(r, c)}};
    if (i < counterexamples.size() && !counterexamples[i].empty())
      j["counterexample"] = counterexamples[i];
    coords.push_back(j);
  }
  json plant = case_json(w.at);
  json trace = json::array();
  for (const TracePoint& p : b.trace) trace.push_back({p.simulations, json_number(p.best)});
  return {{"method", "bilevel: CMA-ES over the plant, the worst ΔD from the linear response"},
          {"found", b.found},
          {"best_value", json_number(b.best_value)},
          {"simulations", b.simulations},
          {"kernel_simulations", w.simulations},
          {"outer_candidates", b.outer_candidates},
          {"interrupted", b.interrupted},
          {"plant", plant},
          {"period", r.period},
          {"pulse_start", r.pulse_start},
          {"periods_after", r.periods_after},
          {"bins", r.bins},
          {"outer_trace", trace},
          {"coordinates", coords}};
}

std::vector<std::string> worst_delay_lines(const BilevelOutcome& b) {
  std::vector<std::string> lines;
  if (b.interrupted) {
    lines.push_back("computed worst ΔD: interrupted before the bracket");
    return lines;
  }
  lines.push_back(fmt::format(
      "computed worst ΔD (bilevel, {} plant{}, {} simulations): max_i A_i / UB_i = {:.6g}",
      b.outer_candidates, b.outer_candidates == 1 ? "" : "s", b.simulations, b.best_value));
  for (const CoordinateBracket& c : b.bracket.coordinates)
    lines.push_back(fmt::format(
        "  A_{} over every |ΔD| <= rho in [{:.6g}, {:.6g}] (width {:.2f}%, lower {}), refined UB "
        "{:.6g}: ratio in [{:.4g}, {:.4g}]; ΔD* switches {} times per period",
        c.coordinate + 1, c.lower, c.upper, 100.0 * c.width(),
        c.judged_status == AmplitudeStatus::Converged ? "judged"
        : c.settled                                   ? "settled"
                                                      : "unsettled",
        c.bound, c.lower / c.bound, c.upper / c.bound, c.switches));
  return lines;
}

}  // namespace esv
