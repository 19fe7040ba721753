#include "cli/mpi_run.h"

#include <cstdlib>
#include <string>
#include <vector>

#include "dist/mpi_block_counter.h"
#include "dist/mpi_driver.h"
#include "dist/rank_share.h"
#include "dist/result_parts.h"
#include "dist/work_blocks.h"
#include "judge/evaluate_case.h"
#include "mc/runner.h"

namespace esv::cli {

namespace {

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

// `esv run` in the distributed frame (dist/mpi_driver.h): the ids still missing are cut into work
// blocks that the ranks take as they finish the last one.
class DistributedRun final : public dist::DistributedCommand {
 public:
  explicit DistributedRun(const RunCommandOptions& opt) : opt_(opt) {}

  void prepare() override { p_ = prepare_run(opt_); }
  std::string folder() const override { return p_.options.out_dir; }
  std::string folder_key() const override { return opt_.out.empty() ? "output.dir" : "--out"; }

  void prepare_folder() override {
    claim_run_folder(opt_, p_.options, folder_key());
    prepare_parts_folder(folder(), opt_.resume, opt_.force);
    RunOptions snap = p_.options;
    snap.force = true;  // prepare_parts_folder already refused or cleared existing results
    snapshot_campaign(p_.spec, opt_.file, snap);
  }

  void plan(const dist::MpiSession& mpi) override {
    part_ = p_.options;
    part_.out_dir = rank_part_dir(folder(), mpi.rank());
    part_.resume = true;  // a part folder may hold rows of an earlier run (kept, never rerun)
    part_.force = false;
    part_.threads = opt_.threads > 0 ? opt_.threads : dist::default_threads();
    if (!mpi.root()) part_.progress = ProgressMode::Never;  // one progress line: rank 0's share
    // Every rank reads the same parts after the folder was prepared and before anyone writes,
    // and cuts the missing ids into the same blocks (dist/work_blocks.h).
    const auto missing = missing_ranges(p_.range, done_ids(p_.spec, result_parts(folder())));
    resumed_ = (p_.range.end - p_.range.begin) - case_count(missing);
    // The runner's chunk: 2 batches of lanes (run_setup.cpp), so blocks fill batches as a
    // single-process run does.
    const std::int64_t size =
        work_block_size(case_count(missing), mpi.size(), part_.threads, kRunChunk);
    blocks_ = work_blocks(missing, size);
  }

  dist::RankWork compute(const dist::MpiSession& mpi) override {
    // Where this rank's time goes (seconds since the start): prepared = cases planned, computed =
    // its last block done, synced = every rank done. Reported in summary.json "run" (phases).
    phase_[0] = seconds_since_start();
    dist::RankWork work;
    dist::BlockCounter counter(mpi);
    for (long long b = counter.next(); b < static_cast<long long>(blocks_.size());
         b = counter.next()) {
      phase_[3] += 1;
      phase_[4] += static_cast<double>(case_count(blocks_[static_cast<std::size_t>(b)]));
      for (const CaseRange& r : blocks_[static_cast<std::size_t>(b)]) {
        // The same kernel choice as a single-process run, so the merged results match it.
        const RunReport rep = run_prepared(p_, r, part_);
        work.evaluated += rep.evaluated;
        if (rep.interrupted) work.interrupted = true;
      }
      if (work.interrupted) break;
    }
    phase_[1] = seconds_since_start();
    return work;
  }

  void after_compute(const dist::MpiSession& mpi) override {
    phase_[2] = seconds_since_start();
    phases_.assign(mpi.root() ? 5 * static_cast<std::size_t>(mpi.size()) : 0, 0.0);
    MPI_Gather(phase_, 5, MPI_DOUBLE, phases_.data(), 5, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }

  int finish(const dist::MpiSession& mpi, const dist::DistributedTotals& all) override {
    const double wall = all.wall_seconds;
    // Not reproducible by nature (clock, machine, rank count): kept apart from "statistics".
    const nlohmann::json run = {{"evaluated_now", all.evaluated},
                                {"resumed", resumed_},
                                {"interrupted", all.interrupted},
                                {"ranks", mpi.size()},
                                {"threads", part_.threads},
                                {"wall_seconds", wall},
                                {"cases_per_second", wall > 0 ? all.evaluated / wall : 0.0},
                                {"phases", rank_phases(phases_, mpi.size())}};
    const nlohmann::json summary =
        merge_parts(p_.spec, folder(), p_.range, run, p_.options.summary);
    const int status = report_run(p_.spec.name, p_.range, summary, all.evaluated, resumed_, wall,
                                  all.interrupted, folder());
    if (!opt_.junit.empty()) write_run_junit(opt_.junit, p_.spec.name, summary, wall);
    return status;
  }

 private:
  const RunCommandOptions& opt_;
  PreparedRun p_;
  RunOptions part_;
  std::vector<std::vector<CaseRange>> blocks_;
  std::int64_t resumed_ = 0;
  double phase_[5] = {0.0, 0.0, 0.0, 0.0, 0.0};  // prepared, computed, synced, blocks, cases
  std::vector<double> phases_;                   // every rank's phase_, on rank 0
};

}  // namespace

bool started_by_mpi_launcher() {
  if (const char* force = std::getenv("ESV_MPI"); force && std::string(force) == "0") return false;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

int run_distributed(const RunCommandOptions& opt) {
  DistributedRun run(opt);
  return dist::run_distributed_command(run);
}

}  // namespace esv::cli
