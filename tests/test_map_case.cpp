// engine/map/map_case.h: the classification rule, on hand-made tail figures.
#include <catch2/catch.hpp>

#include "judge/map_case.h"

using namespace esv::map;

namespace {
CaseOutcome classify(double e0, double m1, double m2, double peak = 0.5, bool blew_up = false) {
  TailFigures f;
  f.blew_up = blew_up;
  f.initial = {e0, 0.1};
  f.previous = {m1, 0.01};
  f.last = {m2, 0.01};
  f.peak = {peak, 0.1};
  return classify_case(f, Eigen::Vector2d(1.0, 1.0)).outcome;
}
}  // namespace

TEST_CASE("map cases: the classification rule", "[map]") {
  CHECK(classify(0.5, 0.1, 0.05) == CaseOutcome::Converged);           // decaying
  CHECK(classify(0.5, 0.01, 0.0104) == CaseOutcome::Converged);        // steady ripple, within 5 %
  CHECK(classify(0.5, 0.01, 0.0106) == CaseOutcome::Undecided);        // growing, still below e0
  CHECK(classify(0.5, 0.4, 0.6) == CaseOutcome::Diverged);             // growing past e0
  CHECK(classify(0.5, 0.0, 0.0, 0.5, true) == CaseOutcome::Diverged);  // blow-up
  CHECK(classify(0.5, 1.2, 1.1, 1.3) == CaseOutcome::LeftBox);         // ends outside sigma = 1
  CHECK(classify(0.5, 0.4, 0.3, 1.3) == CaseOutcome::Converged);       // overshoot, came back
  TailFigures f;
  f.initial = {0.5};
  f.previous = {0.4};
  f.last = {0.3};
  f.peak = {1.3};
  const MapCaseResult r = classify_case(f, Eigen::VectorXd::Constant(1, 1.0));
  CHECK(r.box_exit);
  CHECK(r.tail == 0.3);
  CHECK(r.tail_ratio == Approx(0.75));
  CHECK(r.peak == 1.3);
  CHECK_FALSE(r.settled);  // 0.4 -> 0.3: still decaying by more than 5 %
  f.last = {0.39};
  CHECK(classify_case(f, Eigen::VectorXd::Constant(1, 1.0)).settled);
}
