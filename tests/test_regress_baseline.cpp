// Baseline comparison of `esv regress` (engine/regress/baseline.h): every kind of change the
// regression promises to catch is caught, and an unchanged run is clean.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "bounds/guarantee.h"
#include "io/campaign_file.h"
#include "regress/baseline.h"

namespace {

using esv::regress::Verdict;
using nlohmann::json;

json quantiles(double lo, double mid, double hi) {
  json q = json::array();
  const double p[] = {0.0, 0.05, 0.5, 0.95, 1.0};
  const double v[] = {lo, lo * 1.01, mid, hi * 0.99, hi};
  for (int k = 0; k < 5; ++k) q.push_back({{"p", p[k]}, {"value", v[k]}, {"ci", {v[k], v[k]}}});
  return {{"count", 20}, {"bootstrap_replicates", 1000}, {"quantiles", q}};
}

// Shaped like summary.json's "statistics" (mc/summary.cpp).
json statistics(int n) {
  json s;
  s["cases"] = 20;
  s["counts"] = {{"pass", 20},
                 {"violation", 0},
                 {"diverged", 0},
                 {"inconclusive", 0},
                 {"outside-assumptions", 0}};
  s["worst_ratio"] = quantiles(0.5, 0.9, 0.97);
  json coords = json::array();
  for (int i = 0; i < n; ++i)
    coords.push_back({{"coordinate", i + 1},
                      {"conservatism", quantiles(10.0 + i, 20.0, 300.0)},
                      {"conservatism_refined", quantiles(3.0, 6.0, 80.0)}});
  s["coordinates"] = coords;
  return s;
}

esv::Guarantee ci_guarantee() {
  return esv::compute_guarantee(esv::load_campaign("campaigns/ci/ci_thm1_known_ex32.toml"));
}

bool fails_on(const std::vector<esv::regress::Difference>& d, const std::string& figure) {
  for (const auto& x : d)
    if (x.figure == figure && x.verdict == Verdict::Fail) return true;
  return false;
}

}  // namespace

TEST_CASE("baseline holds the analytic figures and conservatism quantiles", "[regress]") {
  const auto g = ci_guarantee();
  const json b = esv::regress::make_baseline("c", g, statistics(2));
  CHECK(b.at("analytic").at("epsilon_star").get<double>() == *g.eps_star);
  CHECK(b.at("analytic").at("Omega").size() == 2);
  CHECK(b.at("analytic").at("T").at(1).get<double>() == g.finite_time_T(1));
  CHECK(b.at("analytic").at("refined_UB").at(0).get<double>() == (*g.refined_B)(0));
  CHECK(b.at("statistics").at("coordinates").at(1).at("conservatism").at("p50") == 20.0);
  CHECK(b.at("statistics").at("coordinates").at(1).at("conservatism").at("p0") == 11.0);
  CHECK(b.at("counts").at("cases") == 20);
}

TEST_CASE("an identical run has no difference", "[regress]") {
  const auto g = ci_guarantee();
  const json b = esv::regress::make_baseline("c", g, statistics(2));
  const auto d = esv::regress::compare_baseline(b, b);
  CHECK(d.empty());
  CHECK_FALSE(esv::regress::any_failure(d));
  CHECK(esv::regress::format_differences("c", d).empty());
}

TEST_CASE("an analytic figure changed by 1e-6 relative fails; by 1e-12 it is within", "[regress]") {
  const auto g = ci_guarantee();
  const json b = esv::regress::make_baseline("c", g, statistics(2));
  for (const char* key : {"epsilon_star", "epsilon", "D_M"}) {
    json c = b;
    c["analytic"][key] = b["analytic"][key].get<double>() * (1 + 1e-6);
    const auto d = esv::regress::compare_baseline(b, c);
    CHECK(fails_on(d, std::string("analytic.") + key));
    c["analytic"][key] = b["analytic"][key].get<double>() * (1 + 1e-12);
    const auto ok = esv::regress::compare_baseline(b, c);
    REQUIRE(ok.size() == 1);
    CHECK(ok[0].verdict == Verdict::Within);
  }
  for (const char* key : {"delta", "Omega", "refined_UB", "T", "Omega_theta"}) {
    json c = b;
    c["analytic"][key][1] = b["analytic"][key][1].get<double>() * (1 - 1e-6);
    CHECK(fails_on(esv::regress::compare_baseline(b, c), std::string("analytic.") + key + "[2]"));
  }
}

TEST_CASE("conservatism drift beyond the tolerance fails, inside it passes", "[regress]") {
  const auto g = ci_guarantee();
  const json b = esv::regress::make_baseline("c", g, statistics(2));
  json c = b;
  auto& med = c["statistics"]["coordinates"][0]["conservatism"]["p50"];
  med = med.get<double>() * (1 + 1e-4);
  const auto d = esv::regress::compare_baseline(b, c);
  CHECK(fails_on(d, "statistics.coordinates[1].conservatism.p50"));
  CHECK(esv::regress::format_differences("c", d).find("FAIL") != std::string::npos);
  med = b["statistics"]["coordinates"][0]["conservatism"]["p50"].get<double>() * (1 + 1e-8);
  const auto ok = esv::regress::compare_baseline(b, c);
  CHECK_FALSE(esv::regress::any_failure(ok));
  REQUIRE(ok.size() == 1);
  CHECK(ok[0].verdict == Verdict::Within);
  // a looser tolerance accepts the 1e-4 drift
  med = b["statistics"]["coordinates"][0]["conservatism"]["p50"].get<double>() * (1 + 1e-4);
  esv::regress::Tolerances loose;
  loose.statistic_rel = 1e-3;
  CHECK_FALSE(esv::regress::any_failure(esv::regress::compare_baseline(b, c, loose)));
}

TEST_CASE("violations, divergences, count changes and missing figures fail", "[regress]") {
  const auto g = ci_guarantee();
  const json b = esv::regress::make_baseline("c", g, statistics(2));
  {
    json c = b;
    c["counts"]["violation"] = 1;
    CHECK(fails_on(esv::regress::run_failures(c), "counts.violation"));
    CHECK(fails_on(esv::regress::compare_baseline(b, c), "counts.violation"));
  }
  {
    json c = b;
    c["counts"]["diverged"] = 2;
    CHECK(fails_on(esv::regress::compare_baseline(c, c), "counts.diverged"));  // even if baselined
  }
  {
    json c = b;
    c["counts"]["inconclusive"] = 1;
    c["counts"]["pass"] = 19;
    CHECK(fails_on(esv::regress::compare_baseline(b, c), "counts.inconclusive"));
  }
  {
    json c = b;
    c["analytic"].erase("epsilon_star");
    CHECK(fails_on(esv::regress::compare_baseline(b, c), "analytic.epsilon_star"));
    CHECK(fails_on(esv::regress::compare_baseline(c, b), "analytic.epsilon_star"));
  }
  {
    json c = b;
    c["analytic"]["refined_UB"] = nullptr;
    CHECK(fails_on(esv::regress::compare_baseline(b, c), "analytic.refined_UB"));
  }
  CHECK(esv::regress::run_failures(b).empty());
}
