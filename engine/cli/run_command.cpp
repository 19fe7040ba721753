// `esv run FILE [--cases A:B] [--threads N] [--out DIR] [--force | --resume] [--progress M]
// [--kernel scalar|batched]`:
// the Monte Carlo campaign: sample cases inside the assumed bounds, simulate each, check it
// against the guarantee, stream the results to DIR (default results/<name>), summarise.
// Started by an MPI launcher (mpirun, srun) in a build with ESV_WITH_MPI, the ranks share the
// range instead (mpi_run.cpp); the results are the same.
// Exit status: 0 every checked case passed, 1 a violation or divergence, 2 bad input, 130 SIGINT.
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/path_option.h"
#include "cli/run_setup.h"
#include "judge/evaluate_case.h"
#include "mc/runner.h"
#include "results/folder_lock.h"
#ifdef ESV_WITH_MPI
#include "cli/mpi_run.h"
#endif

namespace esv::cli {

namespace {

#ifdef ESV_WITH_MPI
constexpr const char* kMpiFooter =
    "MPI: enabled. Under mpirun/srun the ranks split the case range; each streams DIR/rank-<k>/, "
    "rank 0 merges them into DIR/cases.csv and DIR/summary.json. Default --threads under MPI: the "
    "rank's cores (its binding, or the node's cores / ranks on the node).\n";
#else
constexpr const char* kMpiFooter = "MPI: not built (configure with -DESV_WITH_MPI=ON).\n";
#endif

void run_in_one_process(const RunCommandOptions& opt, int& exit_status) {
  const PreparedRun p = prepare_run(opt);
  // One writer per folder, from the snapshot of the campaign to the summary.
  const std::string key = opt.out.empty() ? "output.dir" : "--out";
  const FolderLock lock = FolderLock::acquire(p.options.out_dir, key);
  claim_run_folder(opt, p.options, key);
  snapshot_campaign(p.spec, opt.file, p.options);
  const RunReport rep = run_prepared(p, p.range, p.options);
  exit_status = report_run(p.spec.name, p.range, rep.summary, rep.evaluated, rep.resumed,
                           rep.wall_seconds, rep.interrupted, p.options.out_dir);
  if (!opt.junit.empty()) write_run_junit(opt.junit, p.spec.name, rep.summary, rep.wall_seconds);
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_status) {
  auto opt = std::make_shared<RunCommandOptions>();
  auto* cmd = app.add_subcommand("run", "Monte Carlo campaign: sample, simulate, check, summarise");
  cmd->add_option("file", opt->file, "campaign file (TOML)")->required();
  cmd->add_option("--cases", opt->cases, "case range A:B (default: all of sampling.cases)");
  cmd->add_option("--out", opt->out, "results folder (default: output.dir or results/<name>)")
      ->check(results_path_check());
  cmd->add_option("--threads", opt->threads,
                  "worker threads (default: all cores; per rank under MPI)")
      ->check(CLI::Range(0, 1024));
  auto* force = cmd->add_flag("--force", opt->force, "replace the results already in the folder");
  cmd->add_flag("--resume", opt->resume, "continue the cases.csv already in the folder")
      ->excludes(force);
  cmd->add_option("--progress", opt->progress,
                  "progress line on stderr: auto (terminal only), "
                  "always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}));
  cmd->add_option("--kernel", opt->kernel,
                  "simulation kernel: auto (ESV_KERNEL if set, else the fastest for this CPU), "
                  "scalar (one case at a time), batched (the widest SIMD lanes this CPU runs) or "
                  "one implementation: avx512 (8 lanes), avx2 (4), sse2 (2), generic8 (AVX-512's 8 "
                  "lanes in baseline code, slow: a check); `esv kernels` lists them. Lanes agree "
                  "with scalar to 1e-12 relative, not bitwise; each is bitwise "
                  "reproducible for any thread count and split");
  cmd->add_flag("--allow-large", opt->allow_large,
                "run even when the estimated work, memory or disk use is above the documented "
                "limits (README: Limits)");
  cmd->add_option("--junit", opt->junit,
                  "also write the checks as JUnit XML to FILE (one testcase per check)");
  cmd->footer(kMpiFooter);
  cmd->callback([opt, &exit_status] {
    check_junit_path(opt->junit, "--junit");
#ifdef ESV_WITH_MPI
    if (started_by_mpi_launcher()) {
      exit_status = run_distributed(*opt);
      return;
    }
#endif
    run_in_one_process(*opt, exit_status);
  });
}

}  // namespace esv::cli
