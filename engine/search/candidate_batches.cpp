#include "search/candidate_batches.h"

#include <algorithm>
#include <cstddef>
#include <map>
#include <span>

#include "judge/batch_evaluate.h"
#include "search/parallel_evaluate.h"
#include "sim/batched_simulate.h"

namespace esv {

std::vector<Evaluation> evaluate_candidate_batch(const CampaignContext& ctx,
                                                 std::span<const Case> cases,
                                                 const BatchedKernel& kernel) {
  std::vector<double> late;
  std::vector<CaseResult> results =
      evaluate_batch(ctx, cases, &kernel, ctx.guarantee.D_M + ctx.guarantee.epsilon, late);
  std::vector<Evaluation> out(cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) {
    out[k].result = std::move(results[k]);
    out[k].envelope_after_first_window = late[k];
    fill_objectives(out[k], late[k]);
  }
  return out;
}

std::vector<Evaluation> evaluate_candidates(const CampaignContext& ctx,
                                            const std::vector<Case>& cases,
                                            const KernelChoice& kernel, int threads) {
  if (!kernel.batched || ctx.loop.n > kMaxBatchedDimension)
    return evaluate_in_parallel(cases, threads,
                                [&](const Case& c) { return evaluate_candidate(ctx, c); });
  // The runs of one class (in the chunk's order), cut into whole SIMD batches: a case's SIMD
  // batch mates are a function of the chunk alone.
  struct Chunk {
    std::vector<std::size_t> where;  // indices into cases
  };
  std::map<int, std::vector<std::size_t>> by_class;
  for (std::size_t k = 0; k < cases.size(); ++k) by_class[batch_group(ctx, cases[k])].push_back(k);
  const auto width = static_cast<std::size_t>(kernel.batched->lanes);
  std::vector<Chunk> chunks;
  for (const auto& [group, members] : by_class)
    for (std::size_t b = 0; b < members.size(); b += width)
      chunks.push_back({std::vector<std::size_t>(
          members.begin() + static_cast<std::ptrdiff_t>(b),
          members.begin() + static_cast<std::ptrdiff_t>(std::min(members.size(), b + width)))});
  const std::vector<std::vector<Evaluation>> done =
      evaluate_in_parallel(chunks, threads, [&](const Chunk& chunk) {
        std::vector<Case> members;
        for (std::size_t k : chunk.where) members.push_back(cases[k]);
        return evaluate_candidate_batch(ctx, members, *kernel.batched);
      });
  std::vector<Evaluation> out(cases.size());
  for (std::size_t c = 0; c < chunks.size(); ++c)
    for (std::size_t m = 0; m < chunks[c].where.size(); ++m) out[chunks[c].where[m]] = done[c][m];
  return out;
}

FalsifyOutcome saved_cases_on_scalar(const CampaignContext& ctx, const FalsifyOutcome& found,
                                     int threads) {
  FalsifyOutcome out = found;
  std::vector<Evaluation*> saved = {&out.paper, &out.paper_centred};
  for (ObjectiveOutcome& oo : out.objectives)
    for (MethodOutcome* m : {&oo.search, &oo.random})
      if (m->found) saved.push_back(&m->best);
  std::vector<Case> cases;
  for (const Evaluation* e : saved) cases.push_back(e->result.drawn);
  const std::vector<Evaluation> again = evaluate_candidates(ctx, cases, KernelChoice{}, threads);
  for (std::size_t k = 0; k < saved.size(); ++k) *saved[k] = again[k];
  return out;
}

}  // namespace esv
