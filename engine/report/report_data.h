// report_data.json: everything scripts/report.py needs beyond summary.json and cases.csv, i.e.
// what only the C++ side can compute: the analytic guarantees of the campaign (bounds engine), the
// traced case's trajectory digest (case_trajectory.h) and the step-halving reruns that give the
// numerical error of the simulated figures the report shows.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "judge/case_result.h"
#include "judge/evaluate_case.h"
#include "report/case_trajectory.h"
#include "report/report_inputs.h"

namespace esv {

// One case evaluated again with every check at dt/2: its figures beside the cases.csv row's.
struct HalfStepRerun {
  std::int64_t id = -1;
  std::string why;  // which figure it is the extreme of
  CaseResult at_dt, at_half_dt;
};

// The same campaign context at half the step (no nested audit).
CampaignContext half_step_context(const CampaignContext& ctx);

// The cases whose figures bound what the report shows: the traced case, and per coordinate the
// least conservative case (its conservatism is the distribution's minimum), deduplicated.
std::vector<HalfStepRerun> rerun_extremes_at_half_step(const CampaignContext& ctx,
                                                       const ReportInputs& in,
                                                       std::int64_t traced_id);

nlohmann::json guarantee_json_for_report(const CampaignContext& ctx);

nlohmann::json report_data_json(const ReportInputs& in, const CampaignContext& ctx,
                                const CaseResult& traced_row, const CaseTrajectory& tr,
                                const std::string& trajectory_stem,
                                const std::vector<HalfStepRerun>& reruns);

}  // namespace esv
