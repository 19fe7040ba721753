#include "search/falsification_rate.h"

#include <fmt/core.h>

#include <stdexcept>

#include "results/json_number.h"
#include "sample/stats.h"

namespace esv {

namespace {

FalsificationRate rate_of(const std::vector<const MethodOutcome*>& methods) {
  FalsificationRate f;
  std::vector<double> sims;
  for (const MethodOutcome* m : methods) {
    if (m->simulations == 0) continue;  // no such method in this run (no random baseline)
    ++f.runs;
    if (m->first_falsified >= 0) sims.push_back(static_cast<double>(m->first_falsified));
  }
  f.falsified = static_cast<std::int64_t>(sims.size());
  if (f.runs == 0) return f;
  const auto k = static_cast<double>(f.falsified), n = static_cast<double>(f.runs);
  f.rate = k / n;
  // Two-sided 95%: the 2.5% and 97.5% quantiles of Beta(k, n-k+1) and Beta(k+1, n-k).
  f.ci_lo = f.falsified == 0 ? 0.0 : beta_quantile(k, n - k + 1, 0.025);
  f.ci_hi = f.falsified == f.runs ? 1.0 : beta_quantile(k + 1, n - k, 0.975);
  if (!sims.empty()) {
    double sum = 0;
    for (const double s : sims) sum += s;
    f.mean_simulations = sum / static_cast<double>(sims.size());
    f.median_simulations = quantile(sims, 0.5);
  }
  return f;
}

nlohmann::json rate_json(const FalsificationRate& f) {
  return {{"runs", f.runs},
          {"falsified", f.falsified},
          {"rate", json_number(f.rate)},
          {"rate_ci95", {json_number(f.ci_lo), json_number(f.ci_hi)}},
          {"mean_simulations_to_first", json_number(f.mean_simulations)},
          {"median_simulations_to_first", json_number(f.median_simulations)}};
}

std::string rate_text(const char* who, const FalsificationRate& f) {
  if (f.runs == 0) return fmt::format("{} -", who);
  std::string s =
      fmt::format("{} {}/{} [{:.2f}, {:.2f}]", who, f.falsified, f.runs, f.ci_lo, f.ci_hi);
  if (f.falsified > 0)
    s += fmt::format(", {:.4g} sims to the first (median {:.4g})", f.mean_simulations,
                     f.median_simulations);
  return s;
}

}  // namespace

std::vector<ObjectiveRates> falsification_rates(const std::vector<FalsifyOutcome>& runs) {
  std::vector<ObjectiveRates> out;
  if (runs.empty()) return out;
  const std::size_t count = runs.front().objectives.size();
  for (const FalsifyOutcome& r : runs) {
    if (r.objectives.size() != count)
      throw std::invalid_argument("falsification_rates: runs searched different objectives");
    for (std::size_t k = 0; k < count; ++k)
      if (r.objectives[k].objective != runs.front().objectives[k].objective)
        throw std::invalid_argument("falsification_rates: runs searched different objectives");
  }
  for (std::size_t k = 0; k < count; ++k) {
    ObjectiveRates o{runs.front().objectives[k].objective, true, {}, {}};
    o.applies = !minimised(o.objective);
    std::vector<const MethodOutcome*> search, random;
    for (const FalsifyOutcome& r : runs) {
      search.push_back(&r.objectives[k].search);
      random.push_back(&r.objectives[k].random);
    }
    o.search = rate_of(search);
    o.random = rate_of(random);
    out.push_back(o);
  }
  return out;
}

nlohmann::json falsification_rates_json(const std::vector<ObjectiveRates>& rates,
                                        const std::vector<std::uint64_t>& seeds) {
  nlohmann::json objs = nlohmann::json::array();
  for (const ObjectiveRates& o : rates) {
    nlohmann::json j = {{"objective", to_string(o.objective)}, {"applies", o.applies}};
    if (o.applies) {
      j["search"] = rate_json(o.search);
      j["random"] = rate_json(o.random);
    }
    objs.push_back(j);
  }
  return {{"seeds", seeds},
          {"definition",
           "a run falsifies when some case reaches objective value >= 1; rate_ci95: two-sided "
           "Clopper-Pearson; simulations to the first falsification over the falsified runs"},
          {"objectives", objs}};
}

std::vector<std::string> falsification_rate_lines(const std::vector<ObjectiveRates>& rates) {
  std::vector<std::string> lines;
  for (const ObjectiveRates& o : rates)
    if (o.applies)
      lines.push_back(fmt::format("{:<10} falsification rate: {}; {}", to_string(o.objective),
                                  rate_text("search", o.search), rate_text("random", o.random)));
  return lines;
}

}  // namespace esv
