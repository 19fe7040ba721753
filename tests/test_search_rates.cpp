// Falsification metrics (search/falsification_rate.h): FR, its Clopper–Pearson interval and the
// simulations to the first falsification, on outcomes whose answers are known by hand.
#include <catch2/catch.hpp>
#include <cmath>

#include "search/falsification_rate.h"

using namespace esv;

namespace {

// One run: objective o, the search first falsified at `search_first` (-1: never), random at
// `random_first`, both with `sims` simulations.
FalsifyOutcome run(Objective o, std::int64_t search_first, std::int64_t random_first,
                   std::int64_t sims = 100) {
  FalsifyOutcome r;
  ObjectiveOutcome oo;
  oo.objective = o;
  oo.search.simulations = sims;
  oo.search.first_falsified = search_first;
  oo.random.simulations = sims;
  oo.random.first_falsified = random_first;
  r.objectives.push_back(oo);
  return r;
}

}  // namespace

TEST_CASE("falsification rate: counts, Clopper-Pearson interval, simulations to the first",
          "[search][rates]") {
  const std::vector<FalsifyOutcome> runs = {
      run(Objective::Tail, 45, -1), run(Objective::Tail, 44, 4), run(Objective::Tail, -1, -1),
      run(Objective::Tail, 33, -1)};
  const auto rates = falsification_rates(runs);
  REQUIRE(rates.size() == 1);
  const FalsificationRate& s = rates[0].search;
  CHECK(s.runs == 4);
  CHECK(s.falsified == 3);
  CHECK(s.rate == 0.75);
  // Exact two-sided 95% for 3 of 4: [0.19412, 0.99369] (Beta quantiles; any table).
  CHECK(s.ci_lo == Approx(0.194120).epsilon(1e-5));
  CHECK(s.ci_hi == Approx(0.993690).epsilon(1e-5));
  CHECK(s.mean_simulations == Approx((45.0 + 44.0 + 33.0) / 3));
  CHECK(s.median_simulations == 44.0);
  const FalsificationRate& r = rates[0].random;
  CHECK(r.falsified == 1);
  CHECK(r.ci_lo == Approx(0.0063095).epsilon(1e-4));  // 1 - 0.975^(1/4)
  CHECK(r.median_simulations == 4.0);
  // None falsified: [0, 1 - 0.025^(1/n)] and no simulation count.
  const auto none =
      falsification_rates({run(Objective::Tail, -1, -1), run(Objective::Tail, -1, -1)});
  CHECK(none[0].search.rate == 0.0);
  CHECK(none[0].search.ci_lo == 0.0);
  CHECK(none[0].search.ci_hi == Approx(1.0 - std::sqrt(0.025)).epsilon(1e-9));
  CHECK(std::isnan(none[0].search.mean_simulations));
  // All falsified: the upper end is 1, the lower 0.025^(1/n).
  const auto all = falsification_rates({run(Objective::Tail, 1, 2), run(Objective::Tail, 3, 4)});
  CHECK(all[0].search.ci_hi == 1.0);
  CHECK(all[0].search.ci_lo == Approx(std::sqrt(0.025)).epsilon(1e-9));
}

TEST_CASE(
    "falsification rate: decay has none, a missing random baseline is not a failure, "
    "mismatched runs are refused",
    "[search][rates]") {
  const auto decay = falsification_rates({run(Objective::Decay, -1, -1)});
  CHECK_FALSE(decay[0].applies);
  CHECK(falsification_rate_lines(decay).empty());
  FalsifyOutcome no_random = run(Objective::Asymptotic, 10, -1);
  no_random.objectives[0].random.simulations = 0;
  const auto r = falsification_rates({no_random});
  CHECK(r[0].random.runs == 0);
  CHECK(std::isnan(r[0].random.rate));
  CHECK(r[0].search.rate == 1.0);
  CHECK_THROWS_AS(
      falsification_rates({run(Objective::Tail, 1, 1), run(Objective::Asymptotic, 1, 1)}),
      std::invalid_argument);
  const auto j = falsification_rates_json(falsification_rates({run(Objective::Tail, 7, -1)}), {9});
  CHECK(j["seeds"][0] == 9);
  CHECK(j["objectives"][0]["search"]["falsified"] == 1);
  CHECK(j["objectives"][0]["random"]["rate"] == 0.0);
}
