#include "judge/step_choice.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "core/input_error.h"
#include "judge/batch_evaluate.h"
#include "judge/case_checks.h"
#include "judge/evaluate_case.h"
#include "sample/sampler.h"
#include "sim/loop_spec.h"

namespace esv {

namespace {

// The pilot: the nominal case (id -1) and the campaign's first cases, all inside the hypothesis.
std::vector<Case> pilot_cases(const CampaignSpec& spec, const CampaignContext& ctx) {
  std::vector<Case> pilot;
  const Case nominal = nominal_case(spec);
  validate(ctx.loop, nominal);
  if (outside_hypothesis(ctx, nominal))
    throw InputError(spec.source_file, "simulation.steps_per_period",
                     "\"auto\" measures the step on the nominal case ([simulation]), which is "
                     "outside the hypothesis: give a number");
  pilot.push_back(nominal);
  const std::int64_t count = std::min<std::int64_t>(kAutoPilotCases, spec.sampling.cases);
  for (std::int64_t id = 0; id < count; ++id) {
    Case c = draw_case(spec, id, ctx.guarantee.epsilon);
    if (!outside_hypothesis(ctx, c)) pilot.push_back(std::move(c));
  }
  return pilot;
}

}  // namespace

StepChoice choose_steps(const CampaignSpec& spec, double fraction) {
  const char* key = "simulation.steps_per_period";
  StepChoice choice;
  choice.fraction = fraction;
  std::vector<Case> pilot;
  for (int s = 4; s <= kAutoStepsMax; s *= 2) {
    CampaignSpec at = spec;
    at.simulation.auto_steps = false;
    at.simulation.steps_per_period = s;
    const CampaignContext ctx = prepare_campaign_at_step(at);
    if (!(ctx.loop.dt < smallest_delay(ctx.loop))) continue;  // validate() would refuse it
    if (pilot.empty()) pilot = pilot_cases(spec, ctx);
    // Every pilot case with its dt/2 rerun: the nominal one on the scalar loop, the drawn ones in
    // the lanes of the widest kernel (audit_fraction 1 audits them all), two halves in parallel.
    at.checks.audit_fraction = 1.0;
    const CampaignContext audited = prepare_campaign_at_step(at);
    std::vector<CaseResult> r(pilot.size());
    const std::size_t drawn = pilot.size() - 1, half = (drawn + 1) / 2;
#pragma omp parallel for schedule(static, 1)
    for (int part = 0; part < 3; ++part) {
      if (part == 0) {
        r[0] = evaluate_case_audited(ctx, pilot[0]);
        continue;
      }
      const std::size_t from = part == 1 ? 1 : 1 + half, to = part == 1 ? 1 + half : pilot.size();
      if (from >= to) continue;
      const std::vector<CaseResult> got =
          evaluate_batch(audited, std::span<const Case>(pilot.data() + from, to - from), nullptr);
      std::copy(got.begin(), got.end(), r.begin() + static_cast<std::ptrdiff_t>(from));
    }
    StepTrial trial{s, ctx.loop.dt, 0.0, INFINITY, -1, static_cast<int>(pilot.size()), true};
    double worst = -1;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const double err = r[k].status == CaseStatus::Diverged ? INFINITY : r[k].audit_error;
      const double margin = r[k].min_margin;
      // A case without a positive margin (a violation) cannot bound its error: skipped, except
      // the nominal one, which must have one.
      if (!(margin > 0)) {
        if (k == 0)
          throw InputError(spec.source_file, key,
                           fmt::format("\"auto\": the nominal case has no positive margin ({:.3g} "
                                       "at {} steps per period), so no step error is small next "
                                       "to it: give a number",
                                       margin, s));
        continue;
      }
      const double ratio = err / margin;
      if (!(ratio <= worst)) {
        worst = ratio;
        trial.error = err;
        trial.margin = margin;
        trial.worst_case = pilot[k].id;
      }
    }
    trial.accepted = trial.error <= fraction * trial.margin;
    choice.trials.push_back(trial);
    if (trial.accepted) {
      choice.steps_per_period = s;
      choice.dt = trial.dt;
      choice.error = trial.error;
      choice.margin = trial.margin;
      choice.worst_case = trial.worst_case;
      choice.pilot_cases = trial.pilot_cases;
      return choice;
    }
  }
  const StepTrial* last = choice.trials.empty() ? nullptr : &choice.trials.back();
  throw InputError(spec.source_file, key,
                   last ? fmt::format("\"auto\": no step up to {} per period has a step-halving "
                                      "error <= {:g} of the margin on every pilot case (at {}: "
                                      "case {} error {:.3g}, margin {:.3g}): give a number",
                                      kAutoStepsMax, fraction, last->steps_per_period,
                                      last->worst_case, last->error, last->margin)
                        : fmt::format("\"auto\": no step up to {} per period is below the "
                                      "smallest delay: give a number",
                                      kAutoStepsMax));
}

}  // namespace esv
