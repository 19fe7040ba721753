// steps_per_period = "auto" (judge/step_choice.h): the chosen step is coarser than the committed 64
// on Example 3.2 and gives the same verdicts; its error test is what the results say; a planted
// too-large fraction picks a step that the per-case dt/2 audit then refuses to call a pass.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/input_error.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"
#include "judge/evaluate_case.h"
#include "judge/step_choice.h"
#include "sample/sampler.h"

using namespace esv;

namespace {
CampaignSpec ex3_2() {
  return load_campaign(std::string(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml"));
}
}  // namespace

TEST_CASE("steps auto: Example 3.2 takes fewer than 64 steps per period, same verdicts",
          "[mc][stepchoice]") {
  CampaignSpec spec = ex3_2();
  REQUIRE(spec.simulation.steps_per_period == 64);
  spec.checks.audit_fraction = 1.0;  // every case audited at both steps
  const CampaignContext fixed = prepare_campaign(spec);
  CHECK_FALSE(fixed.step_choice);
  spec.simulation.auto_steps = true;
  const CampaignContext chosen = prepare_campaign(spec);
  REQUIRE(chosen.step_choice);
  const StepChoice& ch = *chosen.step_choice;
  INFO("chosen " << ch.steps_per_period << " error " << ch.error << " margin " << ch.margin);
  CHECK(ch.steps_per_period >= 4);
  CHECK(ch.steps_per_period < 64);
  CHECK(chosen.spec.simulation.steps_per_period == ch.steps_per_period);
  CHECK(ch.pilot_cases >= 16);  // the nominal case and the drawn ones inside the hypothesis
  CHECK(chosen.loop.dt == ch.dt);
  CHECK(ch.dt == chosen.guarantee.epsilon / (2.0 * ch.steps_per_period));  // ε/(n spp), n = 2
  CHECK(chosen.audit_loop.dt == ch.dt / 2);
  CHECK(ch.error > 0);  // measured, not assumed
  CHECK(ch.error <= kAutoStepFraction * ch.margin);
  REQUIRE_FALSE(ch.trials.empty());
  CHECK(ch.trials.back().accepted);
  for (std::size_t k = 0; k + 1 < ch.trials.size(); ++k) {  // every coarser one was refused
    CHECK_FALSE(ch.trials[k].accepted);
    CHECK(ch.trials[k].error > kAutoStepFraction * ch.trials[k].margin);
    CHECK(ch.trials[k].steps_per_period * 2 == ch.trials[k + 1].steps_per_period);
  }
  int inside = 0;
  for (std::int64_t id = 0; id < 8; ++id) {  // pilot cases themselves (ids < kAutoPilotCases)
    const Case c = draw_case(spec, id, fixed.guarantee.epsilon);
    const CaseResult a = evaluate_case(chosen, c), b = evaluate_case(fixed, c);
    INFO("case " << id << " auto " << to_string(a.status) << " audit " << a.audit_error
                 << " margin " << a.min_margin << "; 64: " << to_string(b.status));
    CHECK(a.status == b.status);
    if (b.status == CaseStatus::OutsideAssumptions) continue;
    ++inside;
    CHECK(a.status == CaseStatus::Pass);
    CHECK(a.audit_error <= spec.checks.audit_tolerance * a.min_margin);
    CHECK(std::abs(a.worst_ratio - b.worst_ratio) <= 1e-3 * b.worst_ratio);
  }
  CHECK(inside >= 4);
}

TEST_CASE("steps auto: a smaller fraction takes a finer step, each coarser one refused",
          "[mc][stepchoice]") {
  CampaignSpec spec = ex3_2();
  spec.simulation.auto_steps = true;
  spec.sampling.cases = 2;  // pilot: the nominal case and cases 0, 1 (fast enough at fine steps)
  const StepChoice loose = choose_steps(spec);
  const StepChoice strict = choose_steps(spec, 1e-6);
  INFO("loose " << loose.steps_per_period << " strict " << strict.steps_per_period);
  CHECK(strict.steps_per_period > loose.steps_per_period);
  CHECK(strict.pilot_cases <= 3);
  CHECK(strict.error <= 1e-6 * strict.margin);
  REQUIRE(strict.trials.size() >= 2);
  for (std::size_t k = 0; k + 1 < strict.trials.size(); ++k) {
    CHECK_FALSE(strict.trials[k].accepted);
    CHECK(strict.trials[k].error > 1e-6 * strict.trials[k].margin);
    CHECK(strict.trials[k + 1].error < strict.trials[k].error);  // halving the step helps
  }
}

TEST_CASE("steps auto: a planted too-large fraction is caught by the dt/2 audit",
          "[mc][stepchoice]") {
  CampaignSpec spec = ex3_2();
  spec.simulation.auto_steps = true;
  spec.checks.audit_fraction = 1.0;
  // The campaign demands an audit error below 1e-5 of each case's margin; a planted fraction of
  // 1e6 accepts the first step validate() allows (4 per period), whose error is above that.
  spec.checks.audit_tolerance = 1e-5;
  const StepChoice planted = choose_steps(spec, 1e6);
  REQUIRE(planted.steps_per_period == 4);
  REQUIRE(planted.error > 1e-5 * planted.margin);
  spec.simulation.auto_steps = false;
  spec.simulation.steps_per_period = planted.steps_per_period;
  const CampaignContext ctx = prepare_campaign(spec);
  int inside = 0, caught = 0;
  for (std::int64_t id = 0; id < 8; ++id) {
    const CaseResult r = evaluate_case(ctx, draw_case(spec, id, ctx.guarantee.epsilon));
    if (r.status == CaseStatus::OutsideAssumptions) continue;
    ++inside;
    INFO("case " << id << " " << to_string(r.status) << " audit " << r.audit_error << " margin "
                 << r.min_margin);
    CHECK(r.status != CaseStatus::Pass);  // never a pass that the audit did not earn
    caught += r.status == CaseStatus::Inconclusive;
  }
  CHECK(inside >= 4);
  CHECK(caught == inside);
}

TEST_CASE("steps auto: the campaign key", "[mc][stepchoice]") {
  const auto read = [](const std::string& value) {
    std::ifstream in(ESV_SOURCE_DIR "/campaigns/paper/ex3_2_theorem1.toml");
    std::stringstream buf;
    buf << in.rdbuf();
    std::string text = buf.str();
    const std::string key = "steps_per_period = 64";
    text.replace(text.find(key), key.size(), "steps_per_period = " + value);
    return parse_campaign(text, "x.toml");
  };
  CHECK(read("\"auto\"").simulation.auto_steps);
  CHECK_FALSE(read("32").simulation.auto_steps);
  CHECK(read("32").simulation.steps_per_period == 32);
  try {
    read("\"fast\"");
    FAIL("\"fast\" accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("simulation.steps_per_period") != std::string::npos);
    CHECK(std::string(e.what()).find("auto") != std::string::npos);
  }
}
