#include "judge/case_result.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/delay_profile.h"

namespace esv {

const char* to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::Pass:
      return "pass";
    case CaseStatus::Violation:
      return "violation";
    case CaseStatus::Diverged:
      return "diverged";
    case CaseStatus::Inconclusive:
      return "inconclusive";
    case CaseStatus::OutsideAssumptions:
      return "outside-assumptions";
  }
  return "?";
}

std::optional<CaseStatus> parse_case_status(const std::string& s) {
  for (auto st : {CaseStatus::Pass, CaseStatus::Violation, CaseStatus::Diverged,
                  CaseStatus::Inconclusive, CaseStatus::OutsideAssumptions})
    if (s == to_string(st)) return st;
  return std::nullopt;
}

CaseResult blank_case_result(const Case& c, int n) {
  CaseResult r;
  r.id = c.id;
  r.drawn = c;
  const std::vector<double> nan(n, NAN);
  r.tail_max = r.omega = r.tail_bound = r.refined_ub = nan;
  r.conservatism = r.conservatism_refined = r.decay_rate = r.delta = nan;
  r.amplitude = r.refined_over_amplitude = r.omega_over_amplitude = nan;
  r.amplitude_status.assign(n, AmplitudeStatus::None);
  return r;
}

CaseResult judge_case(const Case& c, const GuaranteeFigures& g, const EnvelopeRecord& envelope,
                      const TailMax& tail, const DecayFit& decay, const SimulationOutcome& sim,
                      const CheckSpec& checks) {
  const int n = tail.size();
  const auto sized = [n](const std::vector<double>& v, const char* what) {
    if (static_cast<int>(v.size()) != n)
      throw std::invalid_argument(std::string("judge_case: ") + what + " has the wrong length");
  };
  sized(g.delta, "delta");
  sized(g.omega, "omega");
  sized(g.tail_bound, "tail_bound");
  if (!g.refined_ub.empty()) sized(g.refined_ub, "refined_ub");

  CaseResult r = blank_case_result(c, n);
  const double scale = checks.bound_scale;
  r.worst_ratio = envelope.worst_ratio;
  r.worst_coordinate = envelope.worst_coordinate;
  r.worst_time = envelope.worst_time;
  r.worst_theta_ratio = envelope.worst_theta_ratio;
  r.min_margin = envelope.min_margin;
  r.audit_error = sim.audit_error;
  r.note = sim.note;

  bool tail_violated = false, tail_empty = false;
  const double slowest =
      std::max(g.dither_period, slowest_period(c.delay));  // of the forcing (dither, ΔD)
  for (int i = 0; i < n; ++i) {
    r.tail_max[i] = tail.max(i);
    r.omega[i] = scale * g.omega[i];
    r.tail_bound[i] = scale * g.tail_bound[i];
    r.refined_ub[i] = g.refined_ub.empty() ? NAN : scale * g.refined_ub[i];
    r.conservatism[i] = r.omega[i] / r.tail_max[i];
    r.conservatism_refined[i] = r.refined_ub[i] / r.tail_max[i];
    r.delta[i] = g.delta[i];
    r.decay_rate[i] = decay.rate(i);
    if (!sim.diverged && i < static_cast<int>(decay.window_maxima_count())) {
      const AmplitudeEstimate a =
          estimate_asymptotic_amplitude(decay.window_maxima(i), decay.t_start(), decay.window(),
                                        tail.tail_start()[i], r.tail_max[i], g.delta[i], slowest);
      r.amplitude_status[i] = a.status;
      r.amplitude[i] = a.value;
      r.refined_over_amplitude[i] = r.refined_ub[i] / a.value;
      r.omega_over_amplitude[i] = r.omega[i] / a.value;
    }
    if (std::isnan(r.tail_max[i])) {
      tail_empty = true;
      continue;
    }
    if (!(r.tail_max[i] < r.tail_bound[i])) tail_violated = true;
    r.min_margin = std::min(r.min_margin, r.tail_bound[i] - r.tail_max[i]);
  }

  if (sim.diverged) {
    r.status = CaseStatus::Diverged;
  } else if (envelope.saw_nonfinite || !(envelope.worst_ratio < 1.0) ||
             !(envelope.worst_theta_ratio < 1.0) || tail_violated) {
    r.status = CaseStatus::Violation;
  } else if (tail_empty) {
    r.status = CaseStatus::Inconclusive;
    if (r.note.empty()) r.note = "no step in the tail [T_i, T_end]";
  } else if (!std::isnan(sim.audit_error) &&
             !(sim.audit_error <= checks.audit_tolerance * r.min_margin)) {
    r.status = CaseStatus::Inconclusive;
    if (r.note.empty()) r.note = "audit error not small next to the margin";
  } else {
    r.status = CaseStatus::Pass;
  }
  return r;
}

}  // namespace esv
