#include "report/report_data.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "results/json_number.h"
#include "sim/loop_spec.h"

namespace esv {

namespace {

using nlohmann::json;

json amplitude_statuses(const std::vector<AmplitudeStatus>& v) {
  json a = json::array();
  for (AmplitudeStatus s : v) a.push_back(to_string(s));
  return a;
}

json case_figures(const CaseResult& r) {
  return {{"status", to_string(r.status)},
          {"worst_ratio", json_number(r.worst_ratio)},
          {"worst_coordinate", r.worst_coordinate + 1},
          {"worst_time", json_number(r.worst_time)},
          {"worst_theta_ratio", json_number(r.worst_theta_ratio)},
          {"min_margin", json_number(r.min_margin)},
          {"tail_max", json_numbers(r.tail_max)},
          {"conservatism", json_numbers(r.conservatism)},
          {"conservatism_refined", json_numbers(r.conservatism_refined)},
          {"decay_rate", json_numbers(r.decay_rate)},
          {"amplitude", json_numbers(r.amplitude)},
          {"refined_ub_over_amplitude", json_numbers(r.refined_over_amplitude)},
          {"omega_over_amplitude", json_numbers(r.omega_over_amplitude)},
          {"amplitude_status", amplitude_statuses(r.amplitude_status)},
          {"audit_error", json_number(r.audit_error)}};
}

json drawn_json(const Case& c) {
  json H = json::array();
  for (Eigen::Index i = 0; i < c.H.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < c.H.cols(); ++j) row.push_back(c.H(i, j));
    H.push_back(row);
  }
  return {{"tag", c.tag},
          {"theta_star", json_numbers(c.theta_star)},
          {"Q_star", c.Q_star},
          {"H", H},
          {"theta_hat0", json_numbers(c.theta_hat0)},
          {"delay",
           {{"kind", to_string(c.delay.kind)},
            {"amplitude", c.delay.amplitude},
            {"nu", c.delay.nu},
            {"phi", c.delay.phi}}}};
}

}  // namespace

CampaignContext half_step_context(const CampaignContext& ctx) {
  CampaignContext half = ctx;
  half.loop = ctx.audit_loop;
  half.audit_loop.dt = ctx.audit_loop.dt / 2;
  half.spec.checks.audit_fraction = 0.0;  // evaluate_case would otherwise audit again
  return half;
}

std::vector<HalfStepRerun> rerun_extremes_at_half_step(const CampaignContext& ctx,
                                                       const ReportInputs& in,
                                                       std::int64_t traced_id) {
  std::vector<HalfStepRerun> out;
  if (ctx.loop.kind != LoopKind::ContinuousSine) return out;  // sampled-data: no step to halve
  std::vector<std::pair<std::int64_t, std::string>> wanted{{traced_id, "traced case"}};
  for (int i = 0; i < in.n; ++i) {
    const CaseResult* least = nullptr;
    for (const auto& r : in.rows)
      if (r.status == CaseStatus::Pass || r.status == CaseStatus::Violation ||
          r.status == CaseStatus::Inconclusive)
        if (std::isfinite(r.conservatism[i]) &&
            (!least || r.conservatism[i] < least->conservatism[i]))
          least = &r;
    if (least)
      wanted.emplace_back(least->id, "least conservatism, coordinate " + std::to_string(i + 1));
  }
  const CampaignContext half = half_step_context(ctx);
  std::set<std::int64_t> seen;
  for (const auto& [id, why] : wanted) {
    const auto it = std::find_if(in.rows.begin(), in.rows.end(),
                                 [id = id](const CaseResult& r) { return r.id == id; });
    if (it == in.rows.end()) continue;
    if (!seen.insert(id).second) {
      for (auto& r : out)
        if (r.id == id) r.why += "; " + why;
      continue;
    }
    HalfStepRerun rr;
    rr.id = id;
    rr.why = why;
    rr.at_dt = *it;
    rr.at_half_dt = evaluate_case(half, it->drawn);
    out.push_back(std::move(rr));
  }
  return out;
}

json guarantee_json_for_report(const CampaignContext& ctx) {
  const Guarantee& g = ctx.guarantee;
  json j;
  j["theorem"] = to_string(g.theorem);
  j["variant"] = to_string(g.variant);
  j["n"] = g.n;
  j["epsilon"] = g.epsilon;
  j["epsilon_source"] = g.epsilon_source;
  j["epsilon_rule"] = g.epsilon_rule;
  j["q"] = g.q ? json(*g.q) : json(nullptr);
  j["epsilon_star"] = g.eps_star ? json_number(*g.eps_star) : json(nullptr);
  j["epsilon_star_admissible"] =
      g.eps_star_admissible ? json_number(*g.eps_star_admissible) : json(nullptr);
  j["feasible"] = g.feasible;
  j["D_M"] = g.D_M;
  j["sigma0"] = json_numbers(g.sigma0);
  j["sigma"] = json_numbers(g.sigma);
  j["delta"] = json_numbers(g.delta);
  j["Omega"] = json_numbers(g.Omega);
  j["Omega_theta"] = json_numbers(g.Omega_theta);
  j["refined_ub"] = g.refined_B ? json_numbers(*g.refined_B) : json(nullptr);
  j["refinement_stop"] = g.refinement_stop;
  j["finite_time_T"] = json_numbers(g.finite_time_T);
  j["tail_bound"] = json_numbers(ctx.figures.tail_bound);
  j["finite_time_margin"] =
      ctx.spec.guarantee.finite_time_margin > 0 ? ctx.spec.guarantee.finite_time_margin : 0.1;
  j["warnings"] = g.warnings;
  return j;
}

json report_data_json(const ReportInputs& in, const CampaignContext& ctx,
                      const CaseResult& traced_row, const CaseTrajectory& tr,
                      const std::string& trajectory_stem,
                      const std::vector<HalfStepRerun>& reruns) {
  json j;
  j["campaign"] = {{"name", in.spec.name},
                   {"description", in.spec.description},
                   {"file", in.campaign_file},
                   {"found_via", in.campaign_found},
                   {"bound_scale", in.spec.checks.bound_scale},
                   {"audit_fraction", in.spec.checks.audit_fraction},
                   {"audit_tolerance", in.spec.checks.audit_tolerance}};
  j["loop"] = {
      {"kind", ctx.loop.kind == LoopKind::ContinuousSine ? "continuous-sine" : "sampled-square"},
      {"dt", ctx.loop.dt},
      {"horizon", ctx.loop.horizon},
      {"decay_window", ctx.decay_window}};
  j["guarantee"] = guarantee_json_for_report(ctx);
  j["cases_csv_torn_tail"] = in.torn_tail;
  j["traced"] = {
      {"id", tr.id},
      {"drawn", drawn_json(traced_row.drawn)},
      {"row", case_figures(traced_row)},
      {"trajectory_csv", trajectory_stem + ".csv"},
      {"zoom_csv", trajectory_stem + "_zoom.csv"},
      {"zoom_window", {json_number(tr.zoom_begin), json_number(tr.zoom_end)}},
      {"zoom_steps", tr.zoom_t.size()},
      {"buckets", tr.buckets.size()},
      {"bucket_width", tr.buckets.empty() ? 0.0 : tr.buckets[0].t_end - tr.buckets[0].t_begin},
      {"diverged", tr.diverged},
      {"resimulated_worst_ratio", json_number(tr.worst_ratio)},
      {"resimulated_worst_time", json_number(tr.worst_time)},
      {"resimulated_worst_coordinate", tr.worst_coordinate + 1},
      {"resimulated_min_margin", json_number(tr.min_margin)},
      {"half_step_run", tr.half_step_run},
      {"worst_ratio_half_step", json_number(tr.worst_ratio_half_step)},
      {"min_margin_half_step", json_number(tr.min_margin_half_step)},
      {"halving_max", json_numbers(tr.halving_max)},
      {"halving_tail_max", json_numbers(tr.halving_tail_max)}};
  json rr = json::array();
  for (const auto& r : reruns)
    rr.push_back({{"id", r.id},
                  {"why", r.why},
                  {"at_dt", case_figures(r.at_dt)},
                  {"at_half_dt", case_figures(r.at_half_dt)}});
  j["half_step_reruns"] = rr;
  return j;
}

}  // namespace esv
