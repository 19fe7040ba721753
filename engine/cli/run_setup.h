// What `esv run` does the same way in one process and under MPI (mpi_run.cpp): its options, the
// campaign loaded and checked before any case, the results-folder snapshot and the closing lines.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "core/campaign_spec.h"
#include "judge/evaluate_case.h"
#include "mc/runner.h"
#include "sim/batched_kernel.h"

namespace esv::cli {

struct RunCommandOptions {
  std::string file;
  std::string cases;  // "A:B"
  std::string out;
  int threads = 0;  // 0: all cores (one process) or this rank's share of its node (MPI)
  bool force = false;
  bool resume = false;
  std::string progress = "auto";
  // choose_kernel (sim/batched_kernel.h): "auto" (ESV_KERNEL when set, else the fastest path for
  // the CPU), "scalar" (evaluate_case per id), "batched" (evaluate_batch on the widest lanes the
  // CPU runs) or an implementation's name (avx512, avx2, sse2, generic8).
  std::string kernel = "auto";
  bool allow_large = false;  // lift the work, memory and disk limits (mc/work_limits.h)
  std::string junit;         // JUnit XML of the checks (results/junit_report.h); empty: none
};

// The runner's chunk of ids for the batched kernels: two batches of the widest (8 lanes), so
// whole batches of every width (2, 4, 8).
inline constexpr int kRunChunk = 2 * batch::kMaxLanes;

struct PreparedRun {
  CampaignSpec spec;
  CampaignContext ctx;
  RunOptions options;
  CaseRange range;
  KernelChoice kernel;  // --kernel (batched: null for the scalar loops)
};

// run_campaign over `range` with the kernel p.kernel picks (chunks of 16 ids through
// evaluate_batch, or one id at a time through evaluate_case); `options` may differ from
// p.options (an MPI rank's part folder).
RunReport run_prepared(const PreparedRun& p, CaseRange range, const RunOptions& options);

// Loads and checks the campaign (all input errors, InputError, before any case runs).
PreparedRun prepare_run(const RunCommandOptions& opt);

// Refuses (InputError, before anything is written) a folder holding another command's results or
// another campaign's, unless --force (results/results_folder.h); this campaign's own rows are
// left to the run's rules (--resume, --force). `key` names the folder: "--out" or "output.dir".
// Call it holding the folder's lock.
void claim_run_folder(const RunCommandOptions& opt, const RunOptions& o, const std::string& key);

// DIR/campaign.toml: the exact file the results came from, so that report, replay and --resume
// work from the folder alone. A resume against a different campaign file is refused.
// With --resume, first refuses rows (DIR/cases.csv, DIR/rank-<k>/cases.csv) that another campaign
// made (results/row_set_identity.h).
void snapshot_campaign(const CampaignSpec& spec, const std::string& file, const RunOptions& o);

// The JUnit file of `esv run --junit FILE`: refused before any work when its folder cannot be
// written (check_junit_path), written after the summary (write_run_junit).
void check_junit_path(const std::string& path, const std::string& key);
void write_run_junit(const std::string& path, const std::string& name,
                     const nlohmann::json& summary, double wall_seconds);

// Prints the one-line outcome and the results paths; returns the exit status (0 all passed,
// 1 a violation or divergence, 130 interrupted).
int report_run(const std::string& name, CaseRange range, const nlohmann::json& summary,
               std::int64_t evaluated, std::int64_t resumed, double wall_seconds, bool interrupted,
               const std::string& out_dir);

}  // namespace esv::cli
