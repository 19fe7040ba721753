// Campaign runner: draws cases [A, B), hands each to an evaluate function (simulate + check +
// judge, supplied by the caller), and streams the rows to <dir>/cases.csv as they complete.
// Parallel over cases (OpenMP, dynamic schedule); every case's numbers come from the counter RNG,
// so results do not depend on the thread count or order. SIGINT lets in-flight cases finish and
// flushes; a SIGKILL loses at most the row being written, and --resume continues from the file.
// The final summary.json is computed from cases.csv read back and sorted by id, so an interrupted
// and resumed run ends with the same statistics as an uninterrupted one.
//
// Output folder: cases.csv, summary.json, counterexamples/case_<id>.json.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "core/case.h"
#include "judge/case_result.h"
#include "mc/summary.h"

namespace esv {

struct CaseRange {
  std::int64_t begin = 0, end = 0;  // [begin, end)
};

// Must be thread-safe (called concurrently on different cases) and deterministic in the case.
// It never sees outside-assumption cases (the runner records those itself). Its id and drawn
// fields are overwritten by the runner with the sampled case.
using CaseEvaluator = std::function<CaseResult(const Case&)>;
// The same for a chunk of cases at once (results[k] belongs to cases[k]); a case's result must
// not depend on the other cases of its chunk (resume and splits regroup the ids).
using ChunkEvaluator = std::function<std::vector<CaseResult>(std::span<const Case>)>;

enum class ProgressMode { Auto, Never, Always };  // Auto: only when stderr is a terminal

struct RunOptions {
  std::string out_dir;   // results folder (required)
  double epsilon = 0.0;  // dither period ε of the campaign (> 0; the sampler needs it)
  int threads = 0;       // 0 = OpenMP default
  bool resume = false;   // continue an existing cases.csv
  bool force = false;    // replace an existing results folder's files
  ProgressMode progress = ProgressMode::Auto;
  SummaryOptions summary;
  std::string kernel;  // the simulation kernel that ran (summary.json run.kernel); "" = unstated
  nlohmann::json numerics;  // summary.json "numerics" (the step chosen by "auto"); null = none
};

struct RunReport {
  nlohmann::json summary;      // what summary.json holds
  std::int64_t evaluated = 0;  // cases run now
  std::int64_t resumed = 0;    // cases of the range already in cases.csv
  bool interrupted = false;    // stopped by SIGINT before the range was done
  double wall_seconds = 0.0;
};

// Throws InputError for a range outside [0, sampling.cases), ε <= 0, an existing results folder
// without resume/force, or an unwritable folder — all before any case runs. Rethrows the first
// exception of `evaluate` after the in-flight cases finished and were written.
RunReport run_campaign(const CampaignSpec& spec, CaseRange range, const CaseEvaluator& evaluate,
                       const RunOptions& options);

// The same with chunks of up to `chunk` consecutive ids (of those still to do) scheduled as one
// unit: the outside-assumption cases of a chunk are recorded by the runner, the rest go to
// `evaluate` in one call, and the chunk's rows are written as soon as it returns. SIGINT lets the
// in-flight chunks finish; a resume recomputes only the ids missing from cases.csv.
// group (optional): a key per drawn case; chunks then hold cases of one key only (the batched
// evaluator's kernel class: a chunk of one class fills whole SIMD batches).
using CaseGroup = std::function<int(const Case&)>;
RunReport run_campaign_chunked(const CampaignSpec& spec, CaseRange range,
                               const ChunkEvaluator& evaluate, const RunOptions& options,
                               int chunk = 8, const CaseGroup& group = {});

// How run_campaign_chunked cuts the ids still to do into chunks: returns the chunk starts (and
// count at the end) into `todo`, which it may reorder. chunk == 1: one id per chunk, in order.
// chunk > 1: the chunk shrinks (not below kMinChunk) when a run has fewer than 4 chunks per
// thread, and the audited ids (checks.audit_fraction) come first in chunks of their own; with a
// key (key(id), optional), ids are ordered by key (stably) and no chunk holds two keys. Which ids
// share a chunk never changes a row: the evaluators are pure per case.
inline constexpr int kMinChunk = 8;  // batch::kMaxLanes: the widest kernel's batch
std::vector<std::int64_t> plan_chunks(const CampaignSpec& spec, std::vector<std::int64_t>& todo,
                                      int chunk, int threads,
                                      const std::function<int(std::int64_t)>& key = {});

// The rows of several results folders of one campaign (split ranges), merged and summarised as
// if one run had done them all.
nlohmann::json merge_results(const CampaignSpec& spec, const std::vector<std::string>& dirs,
                             const SummaryOptions& options = {});

// "1234/10000 cases, 35.2/s, ETA 4m15s, 0 violations" (no line break).
std::string format_progress(std::int64_t done, std::int64_t total, double rate,
                            std::int64_t violations);

// Dimension of the campaign (length of algorithm.gains).
int campaign_dimension(const CampaignSpec& spec);

}  // namespace esv
