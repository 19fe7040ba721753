// The search's chunks of candidates on the kernel the command picked (`--kernel`, as `esv run`'s:
// sim/batched_kernel.h choose_kernel): the scalar loop, evaluate_candidate() per case, or SIMD
// lanes, evaluate_batch() (judge/batch_evaluate.h) on runs of cases of one kernel class
// (batch_group) cut into whole SIMD batches, with the envelope objective's check from D_M + ε on
// the lanes beside the checks. Threads take cases (scalar) or SIMD batches (lanes); results are
// placed by index, a SIMD batch's members follow from the order of the cases alone, and a case's
// bits do not depend on its mates (one kernel class per SIMD batch): a candidate's Evaluation is
// bitwise the same for any --threads. Lanes agree with the scalar loop to rounding, not bitwise:
// θ̂ to 1e-12 relative; the objective values, built from ϑ̃ (far smaller than θ̂ in a tail), to
// 1e-10 relative on the candidates of tests/test_search_lanes.cpp, more on a value orders of
// magnitude below its bound (2.5e-10 on a tail ratio of 4e-5).
#pragma once

#include <vector>

#include "core/case.h"
#include "judge/evaluate_case.h"
#include "search/falsify.h"
#include "search/objectives.h"
#include "sim/batched_kernel.h"

namespace esv {

// out[k] belongs to cases[k].
std::vector<Evaluation> evaluate_candidates(const CampaignContext& ctx,
                                            const std::vector<Case>& cases,
                                            const KernelChoice& kernel, int threads);

// One SIMD batch of cases of one class on `kernel`: their Evaluations, every objective filled.
std::vector<Evaluation> evaluate_candidate_batch(const CampaignContext& ctx,
                                                 std::span<const Case> cases,
                                                 const BatchedKernel& kernel);

// The cases a search saves (the paper's two, each method's best), judged again on the scalar
// loop: the reference that `esv simulate --replay` and `esv report` rerun, so that a saved file
// replays to the same bits whatever kernel found it. The values the search ranked by (best_value,
// the traces) stay the kernel's; they agree with these to rounding.
FalsifyOutcome saved_cases_on_scalar(const CampaignContext& ctx, const FalsifyOutcome& found,
                                     int threads);

}  // namespace esv
