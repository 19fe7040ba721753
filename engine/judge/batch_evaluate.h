// evaluate_batch(): evaluate_case() for many cases of one campaign, the coarse runs done
// kernel->lanes at a time in SIMD lanes (sim/batched_simulate.h) with the lane-wide checks of
// judge/batched_case_checks.h (bitwise the records the per-case CaseChecks would hold); cases are
// batched only with cases that take the same kernel paths (batch_evaluate.cpp), so a batch of
// ids may run as several partial SIMD batches. Outside-hypothesis cases are judged without
// simulation. The audited cases of the call are rerun at dt/2 in lanes too, batched by the same
// classes at dt/2. Cases the lanes do not take (n > kMaxBatchedDimension) go through
// evaluate_case(). Every ΔD kind takes the lanes, the search's multisine and pieces included.
// The lanes are independent, so a case's
// CaseResult does not depend on which other cases shared its batch (tests/test_mc_batch.cpp); it
// agrees with evaluate_case() to the kernel's rounding (1e-12 relative), not bitwise.
#pragma once

#include <span>
#include <vector>

#include "core/case.h"
#include "judge/case_result.h"
#include "judge/evaluate_case.h"
#include "sim/batched_kernel.h"

namespace esv {

// The batch a case joins (its kernel class; -1 outside the hypothesis): a runner that gives
// evaluate_batch cases of one group gets whole SIMD batches (run_campaign_chunked's group).
int batch_group(const CampaignContext& ctx, const Case& c);

// results[k] belongs to cases[k]. Thread-safe (pure in ctx and cases). kernel: the batched
// implementation (null: default_batched_kernel(), sim/batched_simulate.h).
std::vector<CaseResult> evaluate_batch(const CampaignContext& ctx, std::span<const Case> cases,
                                       const BatchedKernel* kernel = nullptr);

// The same, and for each case the envelope check from `late_start` on as well (the same B_i(t),
// checked from a later start, on the lanes beside the checks): late[k] is its worst
// |ϑ̃_i| / B_i(t) over t >= late_start (+inf after a nonfinite value; NaN outside the
// hypothesis). The search's envelope objective (search/objectives.h) takes D_M + ε.
std::vector<CaseResult> evaluate_batch(const CampaignContext& ctx, std::span<const Case> cases,
                                       const BatchedKernel* kernel, double late_start,
                                       std::vector<double>& late);

}  // namespace esv
