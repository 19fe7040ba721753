#include "mc/summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/input_error.h"
#include "results/cases_csv.h"
#include "results/json_number.h"
#include "sample/stats.h"

namespace esv {

namespace {

using nlohmann::json;

json number(double v) { return json_number(v); }

bool covered(const CaseResult& r) { return r.status != CaseStatus::OutsideAssumptions; }
bool judged(const CaseResult& r) {  // a trajectory whose figures mean something
  return r.status == CaseStatus::Pass || r.status == CaseStatus::Violation ||
         r.status == CaseStatus::Inconclusive;
}

// The tightness bracket [worst found, guaranteed] that this run's cases reached, per bound (the
// same figures as `esv falsify`'s, search/tightness.h): random sampling's answer, which the
// worst-case search can only raise.
json bracket(double found, double guaranteed, std::int64_t id) {
  return {{"worst_found", number(found)},
          {"guaranteed", number(guaranteed)},
          {"ratio", number(found / guaranteed)},
          {"case", id}};
}

json sampled_tightness(const std::vector<CaseResult>& rows, int n) {
  json coords = json::array();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const CaseResult *amp = nullptr, *tail = nullptr, *decay = nullptr;
    for (const auto& r : rows) {
      if (!judged(r)) continue;
      if (r.amplitude.size() > k && std::isfinite(r.amplitude[k]) &&
          (!amp || r.amplitude[k] > amp->amplitude[k]))
        amp = &r;
      if (std::isfinite(r.tail_max[k]) && (!tail || r.tail_max[k] > tail->tail_max[k])) tail = &r;
      if (std::isfinite(r.decay_rate[k]) && r.delta[k] > 0 &&
          (!decay || r.decay_rate[k] / r.delta[k] < decay->decay_rate[k] / decay->delta[k]))
        decay = &r;
    }
    json c = {{"coordinate", i + 1}};
    if (amp) {
      const bool refined = amp->refined_ub.size() > k && std::isfinite(amp->refined_ub[k]);
      c["asymptotic"] =
          bracket(amp->amplitude[k], refined ? amp->refined_ub[k] : amp->omega[k], amp->id);
      c["asymptotic"]["figure"] = refined ? "A_i vs refined UB_i" : "A_i vs Omega_i";
    }
    if (tail) {
      c["tail"] = bracket(tail->tail_max[k], tail->tail_bound[k], tail->id);
      c["tail"]["figure"] = "max_(t>=T_i) |vartheta_err_i| vs Omega_i + dOmega_i";
    }
    if (decay) {
      c["decay"] = bracket(decay->decay_rate[k], decay->delta[k], decay->id);
      c["decay"]["figure"] = "fitted rate_i vs delta_i (smallest)";
    }
    coords.push_back(c);
  }
  const CaseResult* env = nullptr;
  for (const auto& r : rows)
    if (judged(r) && std::isfinite(r.worst_ratio) && (!env || r.worst_ratio > env->worst_ratio))
      env = &r;
  json t = {
      {"source", "this run's cases (sampling); `esv falsify` searches the assumed set for worse"},
      {"coordinates", coords}};
  if (env) {
    t["envelope"] = bracket(env->worst_ratio, 1.0, env->id);
    t["envelope"]["figure"] = "max_(t>=D_M) |vartheta_err_i|/B_i(t) (all i) vs 1";
  }
  return t;
}

json quantiles_with_ci(std::vector<double> values, const SummaryOptions& o, std::uint64_t seed,
                       std::uint32_t stream) {
  std::sort(values.begin(), values.end());
  json out;
  out["count"] = values.size();
  const int replicates = values.empty()
                             ? 1
                             : std::clamp(static_cast<int>(o.bootstrap_work / values.size()),
                                          o.min_replicates, o.max_replicates);
  out["bootstrap_replicates"] = replicates;
  const auto cis =
      bootstrap_quantile_cis(values, o.quantiles, replicates, o.ci_level, seed, stream);
  json qs = json::array();
  for (std::size_t q = 0; q < o.quantiles.size(); ++q)
    qs.push_back({{"p", o.quantiles[q]},
                  {"value", number(quantile_sorted(values, o.quantiles[q]))},
                  {"ci", {number(cis[q].lo), number(cis[q].hi)}}});
  out["quantiles"] = qs;
  return out;
}

json bound_on_failures(std::int64_t k, std::int64_t n, double confidence) {
  return {{"failures", k},
          {"trials", n},
          {"confidence", confidence},
          {"upper_bound", number(clopper_pearson_upper(k, n, confidence))}};
}

}  // namespace

std::vector<CaseResult> canonical_rows(std::vector<CaseResult> rows, int n) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const CaseResult& a, const CaseResult& b) { return a.id < b.id; });
  std::vector<CaseResult> out;
  out.reserve(rows.size());
  for (auto& r : rows) {
    if (!out.empty() && out.back().id == r.id) {
      if (format_case_row(out.back(), n) != format_case_row(r, n))
        throw InputError("cases.csv", "case " + std::to_string(r.id),
                         "appears twice with different results (in two parts of the results)");
      continue;
    }
    out.push_back(std::move(r));
  }
  return out;
}

nlohmann::json summarise_cases(const CampaignSpec& spec, std::vector<CaseResult> rows, int n,
                               const SummaryOptions& o) {
  rows = canonical_rows(std::move(rows), n);
  json s;
  s["campaign"] = spec.name;
  s["theorem"] = to_string(spec.guarantee.theorem);
  s["seed"] = spec.sampling.seed;
  s["design"] = to_string(spec.sampling.design);
  s["cases"] = rows.size();
  s["campaign_cases"] = spec.sampling.cases;
  if (!rows.empty()) s["id_range"] = {rows.front().id, rows.back().id + 1};

  std::map<CaseStatus, std::int64_t> count;
  std::int64_t extremes = 0, audited = 0;
  double max_audit = 0;
  for (const auto& r : rows) {
    ++count[r.status];
    extremes += r.drawn.tag.rfind("extreme", 0) == 0;
    if (!std::isnan(r.audit_error)) {
      ++audited;
      max_audit = std::max(max_audit, r.audit_error);
    }
  }
  json counts;
  for (auto st : {CaseStatus::Pass, CaseStatus::Violation, CaseStatus::Diverged,
                  CaseStatus::Inconclusive, CaseStatus::OutsideAssumptions})
    counts[to_string(st)] = count[st];
  s["counts"] = counts;
  s["extreme_cases"] = extremes;

  // Violation probability among the cases the theorem covers. Primary: inconclusive cases left
  // out (their verdict is unknown, not a failure); conservative: they count as failures.
  const std::int64_t failures = count[CaseStatus::Violation] + count[CaseStatus::Diverged];
  const std::int64_t covered_n =
      static_cast<std::int64_t>(rows.size()) - count[CaseStatus::OutsideAssumptions];
  s["violation_probability"] =
      bound_on_failures(failures, covered_n - count[CaseStatus::Inconclusive], o.confidence);
  s["violation_probability_inconclusive_as_failure"] =
      bound_on_failures(failures + count[CaseStatus::Inconclusive], covered_n, o.confidence);

  // Worst envelope ratios (ties: smaller id first).
  std::vector<const CaseResult*> order;
  for (const auto& r : rows)
    if (covered(r) && !std::isnan(r.worst_ratio)) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const CaseResult* a, const CaseResult* b) {
    return a->worst_ratio > b->worst_ratio;
  });
  json worst = json::array();
  for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < o.worst_cases; ++k) {
    const auto& r = *order[k];
    worst.push_back({{"id", r.id},
                     {"status", to_string(r.status)},
                     {"tag", r.drawn.tag},
                     {"worst_ratio", number(r.worst_ratio)},
                     {"worst_coordinate", r.worst_coordinate + 1},
                     {"worst_time", number(r.worst_time)},
                     {"worst_theta_ratio", number(r.worst_theta_ratio)}});
  }
  s["worst_cases"] = worst;

  std::vector<double> ratios;
  for (const auto& r : rows)
    if (judged(r) && std::isfinite(r.worst_ratio)) ratios.push_back(r.worst_ratio);
  s["worst_ratio"] = quantiles_with_ci(ratios, o, spec.sampling.seed, 0);

  json coords = json::array();
  for (int i = 0; i < n; ++i) {
    std::vector<double> cons, cons_refined, rate_over_delta, tail, amp, refined_over_amp,
        omega_over_amp;
    std::int64_t below = 0, rated = 0;
    std::map<AmplitudeStatus, std::int64_t> amp_status;
    for (const auto& r : rows) {
      if (!judged(r)) continue;
      if (static_cast<int>(r.amplitude_status.size()) > i) ++amp_status[r.amplitude_status[i]];
      if (static_cast<int>(r.amplitude.size()) > i && std::isfinite(r.amplitude[i])) {
        amp.push_back(r.amplitude[i]);
        if (std::isfinite(r.refined_over_amplitude[i]))
          refined_over_amp.push_back(r.refined_over_amplitude[i]);
        if (std::isfinite(r.omega_over_amplitude[i]))
          omega_over_amp.push_back(r.omega_over_amplitude[i]);
      }
      if (std::isfinite(r.conservatism[i])) cons.push_back(r.conservatism[i]);
      if (std::isfinite(r.conservatism_refined[i]))
        cons_refined.push_back(r.conservatism_refined[i]);
      if (std::isfinite(r.tail_max[i])) tail.push_back(r.tail_max[i]);
      if (std::isfinite(r.decay_rate[i]) && r.delta[i] > 0) {
        ++rated;
        below += r.decay_rate[i] < r.delta[i];
        rate_over_delta.push_back(r.decay_rate[i] / r.delta[i]);
      }
    }
    const auto stream = static_cast<std::uint32_t>(1 + 3 * i);
    json c;
    c["coordinate"] = i + 1;
    c["conservatism"] = quantiles_with_ci(cons, o, spec.sampling.seed, stream);
    c["conservatism_refined"] = quantiles_with_ci(cons_refined, o, spec.sampling.seed, stream + 1);
    c["decay_rate_over_delta"] =
        quantiles_with_ci(rate_over_delta, o, spec.sampling.seed, stream + 2);
    c["rate_below_delta"] = below;
    c["rate_fitted"] = rated;
    c["tail_max_largest"] =
        number(tail.empty() ? NAN : *std::max_element(tail.begin(), tail.end()));
    // The asymptotic amplitude (judge/asymptotic_amplitude.h), over the cases where it converged;
    // streams after every coordinate's three above, so adding these changed none of them.
    const auto amp_stream = static_cast<std::uint32_t>(1 + 3 * n + 3 * i);
    json st;
    for (auto a : {AmplitudeStatus::Converged, AmplitudeStatus::Short, AmplitudeStatus::Transient,
                   AmplitudeStatus::Drift, AmplitudeStatus::None})
      st[to_string(a)] = amp_status[a];
    c["amplitude_status"] = st;
    c["amplitude"] = quantiles_with_ci(amp, o, spec.sampling.seed, amp_stream);
    c["refined_ub_over_amplitude"] =
        quantiles_with_ci(refined_over_amp, o, spec.sampling.seed, amp_stream + 1);
    c["omega_over_amplitude"] =
        quantiles_with_ci(omega_over_amp, o, spec.sampling.seed, amp_stream + 2);
    coords.push_back(c);
  }
  s["coordinates"] = coords;
  s["tightness"] = sampled_tightness(rows, n);
  s["audit"] = {{"audited", audited},
                {"max_error", number(audited ? max_audit : NAN)},
                {"inconclusive", count[CaseStatus::Inconclusive]}};
  return s;
}

}  // namespace esv
