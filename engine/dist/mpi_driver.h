// The frame every distributed command (esv run, esv map under mpirun/srun) runs in: the same
// phases, each an agreement point (dist/mpi_session.h) so that a failure on any rank stops every
// rank at the next one: every rank prepares (resolves the campaign); rank 0 takes the folder's
// lock and prepares the folder; every rank plans its share of what is missing and computes it
// into its own part; the ranks' counts are summed; rank 0 merges the parts and reports. A command
// says what each phase does (DistributedCommand); the frame owns the order, the lock, the clock and
// the collectives. Compiled only with ESV_WITH_MPI (like every engine/dist/mpi_*.cpp).
#pragma once

#include <chrono>
#include <string>

#include "dist/mpi_session.h"

namespace esv::dist {

// What one rank's share did.
struct RankWork {
  long long evaluated = 0;
  bool interrupted = false;
};

// Every rank's shares together, for rank 0's report.
struct DistributedTotals {
  long long evaluated = 0;
  bool interrupted = false;  // on any rank
  double wall_seconds = 0.0;
};

class DistributedCommand {
 public:
  virtual ~DistributedCommand() = default;
  // Every rank: resolves the campaign and the options.
  virtual void prepare() = 0;
  // The results folder and the setting that named it (for the lock's messages).
  virtual std::string folder() const = 0;
  virtual std::string folder_key() const = 0;
  // Rank 0, holding the folder's lock: claims the folder and readies it for the parts.
  virtual void prepare_folder() = 0;
  // Every rank, after the folder is ready and before any rank writes: its share of the work.
  virtual void plan(const MpiSession& mpi) = 0;
  // Every rank: computes its share into its own part.
  virtual RankWork compute(const MpiSession& mpi) = 0;
  // Every rank, after every rank computed: the command's own collectives (none by default).
  virtual void after_compute(const MpiSession& /*mpi*/) {}
  // Rank 0: merges the parts and reports; returns the exit status.
  virtual int finish(const MpiSession& mpi, const DistributedTotals& totals) = 0;

  // Seconds since the frame started (set by run_distributed_command).
  double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  friend int run_distributed_command(DistributedCommand& command);
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Runs `command` on every rank; returns the exit status (the same on every rank: rank 0's) and
// throws nothing. An error is printed once, by rank 0 when it hit it too (the same input fails
// the same way everywhere), else by the rank that hit it.
int run_distributed_command(DistributedCommand& command);

}  // namespace esv::dist
