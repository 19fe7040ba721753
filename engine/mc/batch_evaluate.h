// evaluate_batch(): evaluate_case() for many cases of one campaign, the coarse runs done
// batch::kLanes at a time in SIMD lanes (sim/batched_simulate.h) with each case's checks as its
// observer; cases are batched only with cases that take the same kernel paths (batch_evaluate.cpp),
// so a batch of 8 ids may run as several partial SIMD batches. Outside-hypothesis cases are judged without simulation; audit reruns at dt/2 stay
// scalar. The lanes are independent, so a case's CaseResult does not depend on which other cases
// shared its batch (tests/test_mc_batch.cpp); it agrees with evaluate_case() to the kernel's
// rounding (1e-12 relative), not bitwise.
#pragma once

#include <span>
#include <vector>

#include "core/case.h"
#include "mc/case_result.h"
#include "mc/evaluate_case.h"

namespace esv {

// results[k] belongs to cases[k]. Thread-safe (pure in ctx and cases).
std::vector<CaseResult> evaluate_batch(const CampaignContext& ctx, std::span<const Case> cases);

}  // namespace esv
