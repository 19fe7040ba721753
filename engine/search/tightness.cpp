#include "search/tightness.h"

#include <fmt/core.h>

#include <cmath>

#include "results/counterexample.h"
#include "results/json_number.h"

namespace esv {

namespace {
using nlohmann::json;

json case_block(const Case& c) {
  json j = case_json(c);  // results/counterexample.h
  j["id"] = c.id;
  return j;
}

json values_json(const Evaluation& e) {
  json v;
  for (Objective o : all_objectives()) v[to_string(o)] = json_number(e.value(o));
  return v;
}

json evaluation_json(const Evaluation& e) {
  const CaseResult& r = e.result;
  json st = json::array();
  for (AmplitudeStatus s : r.amplitude_status) st.push_back(to_string(s));
  return {{"status", to_string(r.status)},
          {"values", values_json(e)},
          {"amplitude", json_numbers(r.amplitude)},
          {"amplitude_status", st},
          {"tail_max", json_numbers(r.tail_max)},
          {"worst_ratio", json_number(r.worst_ratio)},
          {"decay_rate", json_numbers(r.decay_rate)},
          {"case", case_block(r.drawn)}};
}

json method_json(Objective o, const MethodOutcome& m) {
  json j = {{"found", m.found},
            {"best_value", json_number(m.best_value)},
            {"simulations", m.simulations},
            {"first_violation_at", m.first_violation},
            {"first_falsified_at", m.first_falsified},
            {"evaluations_without_value", m.no_value}};
  if (m.found) {
    j["family"] = to_string(m.best_family);
    j["best"] = evaluation_json(m.best);
    j["tightness"] = tightness_bracket(o, m.best);
  }
  return j;
}
}  // namespace

json tightness_bracket(Objective o, const Evaluation& e) {
  const CaseResult& r = e.result;
  json out = json::array();
  const auto n = r.tail_max.size();
  for (std::size_t i = 0; i < n; ++i) {
    double found = NAN, bound = NAN;
    const char* what = "";
    switch (o) {
      case Objective::Asymptotic:
        found = r.amplitude[i];
        bound = std::isnan(r.refined_ub[i]) ? r.omega[i] : r.refined_ub[i];
        what = std::isnan(r.refined_ub[i]) ? "A_i vs Omega_i" : "A_i vs refined UB_i";
        break;
      case Objective::Tail:
        found = r.tail_max[i];
        bound = r.tail_bound[i];
        what = "max_(t>=T_i) |vartheta_err_i| vs Omega_i + dOmega_i";
        break;
      case Objective::Envelope:
        found = i == 0 ? e.envelope_after_first_window : NAN;
        bound = 1.0;
        what = "max_(t>=D_M+eps) |vartheta_err_i|/B_i(t) (all i) vs 1";
        break;
      case Objective::Decay:
        found = r.decay_rate[i];
        bound = r.delta[i];
        what = "fitted rate_i vs delta_i";
        break;
    }
    out.push_back({{"coordinate", i + 1},
                   {"figure", what},
                   {"worst_found", json_number(found)},
                   {"guaranteed", json_number(bound)},
                   {"ratio", json_number(found / bound)}});
    if (o == Objective::Envelope) break;
  }
  return out;
}

json falsify_json(const CampaignContext& ctx, const FalsifyOutcome& r) {
  const Guarantee& g = ctx.guarantee;
  json j;
  j["format"] = "esv-falsify-1";
  j["campaign"] = ctx.spec.name;
  j["theorem"] = to_string(ctx.spec.guarantee.theorem);
  j["epsilon"] = g.epsilon;
  j["horizon"] = ctx.loop.horizon;
  j["rho"] = ctx.loop.rho;
  // The step every candidate ran at: with steps_per_period = "auto", the one the campaign's
  // error control chose (judge/step_choice.h), as `esv run` takes it.
  j["dt"] = ctx.loop.dt;
  j["steps_per_period"] = ctx.spec.simulation.steps_per_period;
  j["steps_per_period_auto"] = ctx.step_choice.has_value();
  j["simulations"] = r.simulations;
  j["interrupted"] = r.interrupted;
  j["guarantee"] = {{"delta", json_numbers(g.delta)},
                    {"Omega", json_numbers(g.Omega)},
                    {"tail_bound", json_numbers(ctx.figures.tail_bound)},
                    {"tail_start", json_numbers(ctx.figures.tail_start)},
                    {"refined_ub", json_numbers(ctx.figures.refined_ub)}};
  j["paper"] = evaluation_json(r.paper);
  j["paper_centred"] = evaluation_json(r.paper_centred);
  json objs = json::array();
  for (const ObjectiveOutcome& oo : r.objectives) {
    const Objective o = oo.objective;
    json jo = {{"objective", to_string(o)},
               {"sense", minimised(o) ? "minimise" : "maximise"},
               {"paper_value", json_number(r.paper.value(o))},
               {"paper_centred_value", json_number(r.paper_centred.value(o))},
               {"cmaes_starts", oo.cmaes_starts},
               {"search", method_json(o, oo.search)},
               {"random", method_json(o, oo.random)},
               {"search_over_random", json_number(oo.search.best_value / oo.random.best_value)},
               {"search_over_paper", json_number(oo.search.best_value / r.paper.value(o))}};
    objs.push_back(jo);
  }
  j["objectives"] = objs;
  return j;
}

std::vector<std::string> falsify_summary_lines(const FalsifyOutcome& r) {
  std::vector<std::string> lines;
  for (const ObjectiveOutcome& oo : r.objectives) {
    const Objective o = oo.objective;
    if (oo.search.simulations == 0) {  // --inner kernel: the bilevel search's lines follow
      lines.push_back(fmt::format("{:<10} ({}): random {:.6g}  paper {:.6g} (from theta*: {:.6g})",
                                  to_string(o), minimised(o) ? "min" : "max", oo.random.best_value,
                                  r.paper.value(o), r.paper_centred.value(o)));
      continue;
    }
    lines.push_back(fmt::format(
        "{:<10} ({}): search {:.6g} [{} sims, {}]  random {:.6g}  paper {:.6g} (from "
        "theta*: {:.6g})  search/random {:.3g}",
        to_string(o), minimised(o) ? "min" : "max", oo.search.best_value, oo.search.simulations,
        oo.search.found ? to_string(oo.search.best_family) : "-", oo.random.best_value,
        r.paper.value(o), r.paper_centred.value(o), oo.search.best_value / oo.random.best_value));
  }
  return lines;
}

}  // namespace esv
