// The search beyond the assumptions (search/outside.h): the --outside parser, the inflation of
// each bound, and the break rule on classified cases whose answer is known.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "core/input_error.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "search/outside.h"

using namespace esv;

namespace {

CampaignSpec campaign(const std::string& path) {
  return load_campaign(std::string(ESV_SOURCE_DIR) + "/campaigns/" + path);
}

map::MapCaseResult classified(map::CaseOutcome o, double tail, double ratio) {
  map::MapCaseResult r;
  r.outcome = o;
  r.tail = tail;
  r.tail_ratio = ratio;
  return r;
}

}  // namespace

TEST_CASE("--outside: names, factors and what the campaign can inflate", "[search][outside]") {
  const CampaignSpec thm1 = campaign("ci/ci_thm1_uncertain_ex31.toml");
  const auto f = parse_outside("kappa=2,theta=1.5,sigma0=3", thm1);
  REQUIRE(f.size() == 3);
  CHECK(f[0].name == "kappa");
  CHECK(f[0].factor == 2.0);
  CHECK(f[2].factor == 3.0);
  for (const char* bad : {"", "kappa", "=2", "kappa=1", "kappa=0.5", "kappa=101", "kappa=nan",
                          "kappa=2x", "kappa=2,kappa=3", "nonsense=2"})
    CHECK_THROWS_AS(parse_outside(bad, thm1), InputError);
  // κ has no meaning for the 1-D corollaries; ρ none for the sampled-data loop.
  CHECK_THROWS_AS(parse_outside("kappa=2", campaign("paper/ex3_1_corollary2.toml")), InputError);
  CHECK_THROWS_AS(parse_outside("rho=2", campaign("ci/ci_thm2_known_ex42.toml")), InputError);
}

TEST_CASE("--outside: inflating a bound changes that bound only", "[search][outside]") {
  const CampaignSpec s = campaign("ci/ci_thm1_uncertain_ex31.toml");
  const CampaignSpec k = inflate(s, "kappa", 3.0);
  CHECK(k.plant.kappa == 3.0 * s.plant.kappa);
  CHECK(k.plant.mu == s.plant.mu);
  CHECK(inflate(s, "rho", 2.0).plant.mu == 2.0 * s.plant.mu);
  CHECK(inflate(s, "sigma0", 2.0).guarantee.sigma0(0) == 2.0 * s.guarantee.sigma0(0));
  CHECK(inflate(s, "sigma0", 2.0).guarantee.sigma(0) == s.guarantee.sigma(0));  // the box stays
  // θ box [0, 1] widened about its centre.
  const CampaignSpec t = inflate(s, "theta", 3.0);
  CHECK(t.plant.theta_lo(0) == Approx(-1.0));
  CHECK(t.plant.theta_hi(0) == Approx(2.0));
  CHECK_THROWS(inflate(s, "nonsense", 2.0));
}

TEST_CASE("--outside: the break rule and score", "[search][outside]") {
  Eigen::VectorXd sigma0(2), sigma(2);
  sigma0 << 0.5, 0.4;
  sigma << 1.0, 2.0;
  using O = map::CaseOutcome;
  // Blew up: the worst.
  CHECK(std::string(broken_by(classified(O::Diverged, INFINITY, INFINITY), sigma0)) == "blew up");
  CHECK(break_score(classified(O::Diverged, INFINITY, INFINITY), sigma0, sigma) == 3.0);
  // map's `diverged` from a tiny start that rises to its ripple, still inside σ̄0: not broken,
  // but scored by its growth, so the search climbs it.
  const auto rising = classified(O::Diverged, 0.1, 1.5);
  CHECK(broken_by(rising, sigma0) == nullptr);
  CHECK(break_score(rising, sigma0, sigma) == Approx(1.0 - 1.0 / 1.5));
  // Grown past the initial box (max σ̄0 = 0.5).
  CHECK(std::string(broken_by(classified(O::Diverged, 0.6, 1.5), sigma0)) ==
        "grew past the initial box");
  CHECK(break_score(classified(O::Diverged, 0.6, 1.5), sigma0, sigma) == 2.0);
  // Left the a priori box: between 1 and 2.
  const double left = break_score(classified(O::LeftBox, 1.5, 1.0), sigma0, sigma);
  CHECK(left >= 1.0);
  CHECK(left < 2.0);
  // Converged: below 1, larger nearer the box.
  const double a = break_score(classified(O::Converged, 0.2, 0.9), sigma0, sigma);
  const double b = break_score(classified(O::Converged, 1.2, 0.9), sigma0, sigma);
  CHECK(a == Approx(0.1));
  CHECK(b == Approx(0.6));
  CHECK(b < 1.0);
  CHECK(break_score(classified(O::Undecided, 0.01, 1.04), sigma0, sigma) < 1.0);
}
