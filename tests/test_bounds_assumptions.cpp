// Each broken mathematical assumption gives an InputError naming the key (docs/theory.md §1).
#include <catch2/catch.hpp>
#include <functional>

#include "bounds/assumptions.h"
#include "bounds/guarantee.h"
#include "bounds/paper_examples.h"
#include "core/input_error.h"

using namespace esv;

namespace {
std::string key_of(const CampaignSpec& s, std::optional<double> eps = std::nullopt) {
  try {
    compute_guarantee(s, eps);
  } catch (const InputError& e) {
    CHECK(e.file() == s.source_file);
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
    return e.key();
  }
  return "<no error>";
}
CampaignSpec with(const std::string& name, const std::function<void(CampaignSpec&)>& f) {
  CampaignSpec s = paper_example(name);
  f(s);
  return s;
}
}  // namespace

TEST_CASE("paper examples pass the checks", "[bounds][assumptions]") {
  for (const auto& name : paper_example_names()) CHECK(key_of(paper_example(name)) == "<no error>");
}

TEST_CASE("A1: incommensurable delays", "[bounds][assumptions]") {
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.plant.input_delays(0) = std::sqrt(2.0); })) ==
        "plant.input_delays");
  // ... unless the multiplier search is allowed far enough: 1.5/2.0 within 1e-9 needs m = (3, 4)
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.guarantee.max_multiplier = 3; })) ==
        "plant.input_delays");
  const auto m =
      commensurable_multipliers((Eigen::VectorXd(3) << 1.5, 2.5, 3.0).finished(), 1e-9, 1000);
  REQUIRE(m);
  CHECK(*m == std::vector<int>{3, 5, 6});
  // relative tolerance: 2.0000001 is not 2 at 1e-9, is at 1e-6
  const Eigen::VectorXd d = (Eigen::VectorXd(2) << 1.0, 2.0000001).finished();
  CHECK(commensurable_multipliers(d, 1e-6, 1000) == std::vector<int>{1, 2});
  CHECK(commensurable_multipliers(d, 1e-9, 10) == std::nullopt);
}

TEST_CASE("A5: epsilon must be D_j/(q m_j)", "[bounds][assumptions]") {
  CHECK(key_of(paper_example("ex3_2_theorem1"), 0.3) == "--epsilon");
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.algorithm.epsilon = 0.3; })) ==
        "algorithm.epsilon");
  CHECK(key_of(with("ex4_3_known", [](auto& s) { s.algorithm.epsilon = 0.4; })) ==
        "algorithm.epsilon");
  CHECK(key_of(paper_example("ex3_2_theorem1"), 1.0 / 6.0) == "<no error>");
  // single delay (Theorem 2) and the corollaries: any ε
  CHECK(key_of(paper_example("ex4_2_theorem2"), 0.0123) == "<no error>");
  CHECK(key_of(paper_example("ex3_1_corollary2"), 0.0123) == "<no error>");
  CHECK(key_of(paper_example("ex3_2_theorem1"), -1.0) == "--epsilon");
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) {
          s.algorithm.epsilon.reset();
          s.algorithm.q = 0;
        })) == "algorithm.q");
}

TEST_CASE("A4: H_bar definite", "[bounds][assumptions]") {
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.plant.H_bar(1, 1) = -2.0; })) ==
        "plant.H_bar");
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.plant.H_bar(1, 1) = 0.0; })) ==
        "plant.H_bar");
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.plant.H_bar(0, 1) = 1.0; })) ==
        "plant.H_bar");
}

TEST_CASE("gains: k_i h_bar_i < 0", "[bounds][assumptions]") {
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.algorithm.gains(1) = 0.003; })) ==
        "algorithm.gains");
  CHECK(key_of(with("ex3_3_known", [](auto& s) { s.algorithm.gains(0) = -0.2e-3; })) ==
        "algorithm.gains");
  CHECK(key_of(with("ex3_1_corollary2", [](auto& s) { s.algorithm.gains(0) = 0.003; })) ==
        "algorithm.gains");
  CHECK(key_of(with("ex3_1_corollary2", [](auto& s) { s.plant.extremum = Extremum::Maximum; })) ==
        "algorithm.gains");
}

TEST_CASE("amplitudes, boxes, delays, h range", "[bounds][assumptions]") {
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.algorithm.amplitudes(0) = 0.0; })) ==
        "algorithm.amplitudes");
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.guarantee.sigma0(0) = 0.0; })) ==
        "guarantee.sigma0");
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.guarantee.sigma(1) = 0.5; })) ==
        "guarantee.sigma");
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.plant.input_delays(0) = 0.0; })) ==
        "plant.input_delays");
  CHECK(key_of(with("ex3_2_theorem1", [](auto& s) { s.plant.output_delay = 0.0; })) ==
        "plant.output_delay");
  CHECK(key_of(with("ex4_2_theorem2", [](auto& s) { s.plant.input_delays(1) = -1.0; })) ==
        "plant.input_delays");
  CHECK(key_of(with("ex4_2_theorem2", [](auto& s) { s.plant.output_delay = 1.0; })) ==
        "plant.output_delay");
  CHECK(key_of(with("ex3_1_corollary2", [](auto& s) { s.plant.h_m = 0.0; })) == "plant.h_m");
  CHECK(key_of(with("ex3_1_corollary2", [](auto& s) { s.plant.h_M = 0.5; })) == "plant.h_M");
  CHECK(key_of(with("ex3_1_corollary2", [](auto& s) { s.algorithm.dither = Dither::Square; })) ==
        "algorithm.dither");
  CHECK(key_of(with("ex4_2_theorem2", [](auto& s) { s.algorithm.dither = Dither::Sine; })) ==
        "algorithm.dither");
}

TEST_CASE("kappa too large for H to stay definite: a warning", "[bounds][assumptions]") {
  const Guarantee ok = compute_guarantee(paper_example("ex3_3_uncertain"));
  CHECK(ok.warnings.empty());
  const Guarantee w =
      compute_guarantee(with("ex3_3_uncertain", [](auto& s) { s.plant.kappa = 0.8; }));
  REQUIRE(w.warnings.size() == 1);
  CHECK(w.warnings[0].find("kappa") != std::string::npos);
}
