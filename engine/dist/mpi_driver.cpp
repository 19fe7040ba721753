#include "dist/mpi_driver.h"

#include <exception>
#include <optional>

#include "results/folder_lock.h"

namespace esv::dist {

int run_distributed_command(DistributedCommand& command) {
  MpiSession mpi;
  int status = 0;
  try {
    command.start_ = std::chrono::steady_clock::now();
    agreed(mpi, [&] { command.prepare(); });
    std::optional<FolderLock> lock;  // rank 0 holds the folder; every rank writes its own part
    agreed(mpi, [&] {
      if (!mpi.root()) return;
      lock.emplace(FolderLock::acquire(command.folder(), command.folder_key()));
      command.prepare_folder();
    });
    agreed(mpi, [&] { command.plan(mpi); });
    RankWork mine;
    agreed(mpi, [&] { mine = command.compute(mpi); });
    command.after_compute(mpi);
    long long evaluated = mine.evaluated;
    int interrupted = mine.interrupted ? 1 : 0;
    DistributedTotals totals;
    int interrupted_any = 0;
    MPI_Allreduce(&evaluated, &totals.evaluated, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&interrupted, &interrupted_any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    totals.interrupted = interrupted_any != 0;
    agreed(mpi, [&] {
      if (!mpi.root()) return;
      totals.wall_seconds = command.seconds_since_start();
      status = command.finish(mpi, totals);
    });
  } catch (...) {
    return finish_on_every_rank(std::current_exception(), status);
  }
  return finish_on_every_rank(nullptr, status);
}

}  // namespace esv::dist
