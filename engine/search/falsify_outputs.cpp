#include "search/falsify_outputs.h"

#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "judge/map_case.h"
#include "results/atomic_file.h"
#include "results/counterexample.h"
#include "results/json_number.h"
#include "search/candidate_batches.h"
#include "search/falsification_rate.h"
#include "search/tightness.h"
#include "search/worst_delay_report.h"

namespace esv {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Per seed, objective and method: the best value and the simulations to the first falsification
// and to the first violating or diverging case (-1: none).
void write_seeds_csv(const fs::path& path, const std::vector<FalsifyOutcome>& runs,
                     const std::vector<std::uint64_t>& seeds) {
  std::string out = "seed,objective,method,simulations,best,first_falsified,first_violation\n";
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (const ObjectiveOutcome& oo : runs[k].objectives)
      for (const auto* m : {&oo.search, &oo.random})
        if (m->simulations > 0)
          out += fmt::format("{},{},{},{},{:.17g},{},{}\n", seeds[k], to_string(oo.objective),
                             m == &oo.search ? "search" : "random", m->simulations, m->best_value,
                             m->first_falsified, m->first_violation);
  write_file_atomically(path, out, "--out");
}

json outside_json(const CampaignSpec& spec, const OutsideRunInfo& o,
                  const std::vector<OutsideSweep>& sweeps) {
  json js = json::array();
  for (const OutsideSweep& sw : sweeps) {
    json steps = json::array();
    for (const OutsideStep& st : sw.steps) {
      json outcomes;
      for (auto c : {map::CaseOutcome::Converged, map::CaseOutcome::Diverged,
                     map::CaseOutcome::LeftBox, map::CaseOutcome::Undecided})
        outcomes[map::to_string(c)] = st.outcomes[static_cast<int>(c)];
      json j = {{"factor", st.scale},
                {"certified", st.certified},
                {"reason", st.reason},
                {"simulated", st.simulated},
                {"sim_reason", st.sim_reason},
                {"simulations", st.simulations},
                {"worst_break_score", json_number(st.worst_score)},
                {"broke", st.broke},
                {"first_break_at", st.first_break},
                {"outcomes", outcomes}};
      if (st.simulations > 0) {
        j["worst_outcome"] = map::to_string(st.worst_outcome);
        j["worst_break"] = st.worst_break;
        j["worst_case"] = case_json(st.worst_case);
        j["worst_case"]["id"] = st.worst_case.id;
      }
      steps.push_back(j);
    }
    js.push_back({{"bound", sw.bound.name},
                  {"max_factor", sw.bound.factor},
                  {"certified_up_to", json_number(sw.certified_up_to)},
                  {"stops_certifying_at", json_number(sw.stops_certifying)},
                  {"stop_reason", sw.stop_reason},
                  {"breaks_at", json_number(sw.breaks_at)},
                  {"holds_to", json_number(sw.holds_to)},
                  {"interrupted", sw.interrupted},
                  {"steps", steps}});
  }
  return {{"format", "esv-outside-1"},
          {"campaign", spec.name},
          {"campaign_file", o.campaign_file},
          {"theorem", to_string(spec.guarantee.theorem)},
          {"budget", o.budget},
          {"steps", o.steps},
          {"bisections", o.bisections},
          {"seed", o.seed},
          {"break_score",
           "< 1 while the loop holds (max of the last window's peak over the a priori box and "
           "its growth 1 - m1/m2), 1..2 left the a priori box, 2 grew past the initial box, 3 "
           "blew up (engine/search/outside.h)"},
          {"sweeps", js}};
}

// One row per factor searched, in sweep order.
std::string outside_csv(const std::vector<OutsideSweep>& sweeps) {
  std::string out =
      "bound,factor,certified,simulated,simulations,worst_break_score,worst_outcome,broke,"
      "first_break_at,broken_by\n";
  for (const OutsideSweep& sw : sweeps)
    for (const OutsideStep& st : sw.steps)
      out += fmt::format("{},{:.17g},{},{},{},{:.17g},{},{},{},{}\n", sw.bound.name, st.scale,
                         st.certified ? 1 : 0, st.simulated ? 1 : 0, st.simulations, st.worst_score,
                         st.simulations > 0 ? map::to_string(st.worst_outcome) : "",
                         st.broke ? 1 : 0, st.first_break, st.worst_break);
  return out;
}

}  // namespace

std::string save_falsify_case(const fs::path& dir, const std::string& name,
                              const CampaignSpec& spec, double epsilon, const Evaluation& e) {
  const std::string written = write_counterexample(dir.string(), spec, epsilon, e.result);
  const fs::path to = dir / (name + ".json");
  fs::rename(written, to);
  return to.filename().string();
}

void write_falsify_outputs(const fs::path& dir, const CampaignContext& ctx, const FalsifyRunInfo& o,
                           const std::vector<FalsifyOutcome>& runs,
                           const std::vector<std::uint64_t>& seeds,
                           const std::optional<BilevelOutcome>& computed) {
  const std::string& kernel = o.kernel;
  const int threads = o.threads;
  const double eps = ctx.guarantee.epsilon;
  const FalsifyOutcome& r = runs.front();  // the cases and traces are the first seed's
  json j = falsify_json(ctx, r);
  // Cases found on the lanes are saved as the scalar loop judges them (replayed bitwise).
  const FalsifyOutcome cases = kernel == "scalar" ? r : saved_cases_on_scalar(ctx, r, threads);
  j["falsification"] = falsification_rates_json(falsification_rates(runs), seeds);
  j["budget"] = o.budget;
  j["kernel"] = kernel;
  j["seed"] = o.seed;
  j["restarts"] = o.restarts;
  j["seeds"] = o.seeds;
  j["interrupted"] = runs.back().interrupted || static_cast<int>(runs.size()) < o.seeds;
  j["campaign_file"] = o.campaign_file;
  j["paper"]["counterexample"] = save_falsify_case(dir, "paper", ctx.spec, eps, cases.paper);
  j["paper_centred"]["counterexample"] =
      save_falsify_case(dir, "paper_centred", ctx.spec, eps, cases.paper_centred);
  for (std::size_t k = 0; k < r.objectives.size(); ++k) {
    const ObjectiveOutcome& oo = r.objectives[k];
    const std::string name = to_string(oo.objective);
    json& jo = j["objectives"][k];
    if (oo.search.found)
      jo["search"]["counterexample"] = save_falsify_case(dir, "best_" + name + "_search", ctx.spec,
                                                         eps, cases.objectives[k].search.best);
    if (oo.random.found)
      jo["random"]["counterexample"] = save_falsify_case(dir, "best_" + name + "_random", ctx.spec,
                                                         eps, cases.objectives[k].random.best);
    if (oo.objective == Objective::Asymptotic && computed) {
      // ΔD*_i's judged case per coordinate (the scalar loop's), replayable as any counterexample.
      std::vector<std::string> files;
      for (std::size_t i = 0; i < computed->bracket.judged.size(); ++i) {
        Evaluation e;
        e.result = computed->bracket.judged[i];
        files.push_back(
            save_falsify_case(dir, fmt::format("worst_delay_{}", i + 1), ctx.spec, eps, e));
      }
      jo["computed"] = worst_delay_json(*computed, files);
    }
  }
  write_file_atomically(dir / "falsify.json", j.dump(2) + "\n", "--out");
  std::string trace = "objective,method,simulations,best\n";
  for (const ObjectiveOutcome& oo : r.objectives)
    for (const auto* m : {&oo.search, &oo.random})
      for (const TracePoint& p : m->trace)
        trace += fmt::format("{},{},{},{:.17g}\n", to_string(oo.objective),
                             m == &oo.search ? "search" : "random", p.simulations, p.best);
  write_file_atomically(dir / "trace.csv", trace, "--out");
  write_seeds_csv(dir / "seeds.csv", runs, seeds);
}

void write_outside_outputs(const fs::path& dir, const CampaignSpec& spec,
                           const OutsideRunInfo& info, const std::vector<OutsideSweep>& sweeps) {
  write_file_atomically(dir / "outside.json", outside_json(spec, info, sweeps).dump(2) + "\n",
                        "--out");
  write_file_atomically(dir / "outside.csv", outside_csv(sweeps), "--out");
}

}  // namespace esv
