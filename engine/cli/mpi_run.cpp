#include "cli/mpi_run.h"

#include <fmt/core.h>
#include <mpi.h>
#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/mpi_session.h"
#include "core/input_error.h"
#include "dist/rank_share.h"
#include "dist/result_parts.h"
#include "dist/work_blocks.h"
#include "judge/evaluate_case.h"
#include "mc/runner.h"
#include "results/folder_lock.h"

namespace esv::cli {

namespace {

// Hands out work-block numbers: rank k first takes block k, then asks for the next unclaimed one
// (an atomic fetch-and-add on a counter in rank 0's memory, passive target: rank 0 keeps
// computing while others take blocks). Every rank calls the constructor and destructor
// (collectives).
class BlockCounter {
 public:
  explicit BlockCounter(const MpiSession& mpi) : rank_(mpi.rank()), ranks_(mpi.size()) {
    MPI_Win_allocate(mpi.root() ? static_cast<MPI_Aint>(sizeof(long long)) : 0, sizeof(long long),
                     MPI_INFO_NULL, MPI_COMM_WORLD, &base_, &win_);
    if (mpi.root()) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win_);
      *base_ = ranks_;  // blocks 0..ranks-1 are taken by their rank without asking
      MPI_Win_unlock(0, win_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Win_lock_all(0, win_);
  }
  ~BlockCounter() {
    MPI_Win_unlock_all(win_);
    MPI_Win_free(&win_);
  }
  BlockCounter(const BlockCounter&) = delete;
  BlockCounter& operator=(const BlockCounter&) = delete;
  long long next() {
    if (first_) {
      first_ = false;
      return rank_;
    }
    const long long one = 1;
    long long got = 0;
    MPI_Fetch_and_op(&one, &got, MPI_LONG_LONG, 0, 0, MPI_SUM, win_);
    MPI_Win_flush(0, win_);
    return got;
  }

 private:
  int rank_, ranks_;
  bool first_ = true;
  long long* base_ = nullptr;
  MPI_Win win_ = MPI_WIN_NULL;
};

// Per rank: seconds from t0 to the plan, computing its blocks, idle until the slowest rank was
// done, and how many blocks and cases it ran (the merge is after, outside wall_seconds too).
nlohmann::json rank_phases(const std::vector<double>& p, int ranks) {
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < ranks; ++r) {
    const double* q = p.data() + 5 * static_cast<std::size_t>(r);
    out.push_back({{"rank", r},
                   {"prepare_seconds", q[0]},
                   {"compute_seconds", q[1] - q[0]},
                   {"idle_seconds", q[2] - q[1]},
                   {"blocks", static_cast<long long>(q[3])},
                   {"cases", static_cast<long long>(q[4])}});
  }
  return out;
}

}  // namespace

int run_distributed(const RunCommandOptions& opt) {
  MpiSession mpi;
  int status = 0;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    PreparedRun p;
    agreed(mpi, [&] { p = prepare_run(opt); });
    const std::string dir = p.options.out_dir;
    std::optional<FolderLock> lock;  // rank 0 holds the folder; every rank writes its own part
    agreed(mpi, [&] {
      if (!mpi.root()) return;
      const std::string key = opt.out.empty() ? "output.dir" : "--out";
      lock.emplace(FolderLock::acquire(dir, key));
      claim_run_folder(opt, p.options, key);
      prepare_parts_folder(dir, opt.resume, opt.force);
      RunOptions snap = p.options;
      snap.force = true;  // prepare_parts_folder already refused or cleared existing results
      snapshot_campaign(p.spec, opt.file, snap);
    });

    RunOptions part = p.options;
    part.out_dir = rank_part_dir(dir, mpi.rank());
    part.resume = true;  // a part folder may hold rows of an earlier run (kept, never rerun)
    part.force = false;
    part.threads = opt.threads > 0 ? opt.threads : default_threads();
    if (!mpi.root()) part.progress = ProgressMode::Never;  // one progress line: rank 0's share

    // Every rank reads the same parts after the folder was prepared and before anyone writes,
    // and cuts the missing ids into the same blocks (dist/work_blocks.h).
    std::vector<std::vector<CaseRange>> blocks;
    std::int64_t resumed = 0;
    agreed(mpi, [&] {
      const auto missing = missing_ranges(p.range, done_ids(p.spec, result_parts(dir)));
      resumed = (p.range.end - p.range.begin) - case_count(missing);
      // The runner's chunk: 2 batches of lanes (run_setup.cpp), so blocks fill batches as a
      // single-process run does.
      const std::int64_t size =
          work_block_size(case_count(missing), mpi.size(), part.threads, kRunChunk);
      blocks = work_blocks(missing, size);
    });

    long long evaluated = 0;
    int interrupted = 0;
    // Where each rank's time goes (seconds since t0): prepared = cases planned, computed = its
    // last block done, synced = every rank done. Reported in summary.json "run" (phases).
    const auto since_t0 = [&t0] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    // prepared, computed, synced, blocks, cases
    double phase[5] = {since_t0(), 0.0, 0.0, 0.0, 0.0};
    {
      BlockCounter counter(mpi);
      agreed(mpi, [&] {
        for (long long b = counter.next(); b < static_cast<long long>(blocks.size());
             b = counter.next()) {
          phase[3] += 1;
          phase[4] += static_cast<double>(case_count(blocks[static_cast<std::size_t>(b)]));
          for (const CaseRange& r : blocks[static_cast<std::size_t>(b)]) {
            // The same kernel choice as a single-process run, so the merged results match it.
            const RunReport rep = run_prepared(p, r, part);
            evaluated += rep.evaluated;
            if (rep.interrupted) interrupted = 1;
          }
          if (interrupted) break;
        }
        phase[1] = since_t0();
      });
    }
    phase[2] = since_t0();
    std::vector<double> phases(mpi.root() ? 5 * static_cast<std::size_t>(mpi.size()) : 0);
    MPI_Gather(phase, 5, MPI_DOUBLE, phases.data(), 5, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    long long evaluated_all = 0;
    int interrupted_any = 0;
    MPI_Allreduce(&evaluated, &evaluated_all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&interrupted, &interrupted_any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);

    agreed(mpi, [&] {
      if (!mpi.root()) return;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // Not reproducible by nature (clock, machine, rank count): kept apart from "statistics".
      const nlohmann::json run = {{"evaluated_now", evaluated_all},
                                  {"resumed", resumed},
                                  {"interrupted", interrupted_any != 0},
                                  {"ranks", mpi.size()},
                                  {"threads", part.threads},
                                  {"wall_seconds", wall},
                                  {"cases_per_second", wall > 0 ? evaluated_all / wall : 0.0},
                                  {"phases", rank_phases(phases, mpi.size())}};
      const nlohmann::json summary = merge_parts(p.spec, dir, p.range, run, p.options.summary);
      status = report_run(p.spec.name, p.range, summary, evaluated_all, resumed, wall,
                          interrupted_any != 0, dir);
      if (!opt.junit.empty()) write_run_junit(opt.junit, p.spec.name, summary, wall);
    });
  } catch (...) {
    return finish_on_every_rank(std::current_exception(), status);
  }
  return finish_on_every_rank(nullptr, status);
}

}  // namespace esv::cli
