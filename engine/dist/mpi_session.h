// What every distributed command (esv run, esv map under mpirun/srun) shares: the MPI session,
// the agreement points at which all ranks learn whether one failed, the threads per rank, and the
// last collective that prints a rank's own error and hands every rank the root's exit status.
// Compiled only with ESV_WITH_MPI (like every engine/dist/mpi_*.cpp and engine/cli/mpi_*.cpp).
#pragma once

#include <fmt/core.h>
#include <mpi.h>

#include <chrono>
#include <exception>
#include <thread>

#include "core/input_error.h"

namespace esv::dist {

// MPI_Init on construction, MPI_Finalize on destruction (also while an exception unwinds, so
// that mpirun sees a clean exit on every rank).
class MpiSession {
 public:
  MpiSession() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;  // only the main thread calls MPI; OpenMP workers never do
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owner_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() {
    if (owner_) MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

 private:
  bool owner_ = false;
  int rank_ = 0, size_ = 1;
};

// Thrown on the ranks that must end quietly with `status` (the message is printed elsewhere).
struct QuietStop {
  int status;
};

// Completes a non-blocking collective, sleeping between tests: a rank that finished its share
// early waits for the others without spinning on a core (MPI's blocking calls busy-poll), which
// matters where ranks share cores with each other or with other work.
inline void wait_for(int /*started*/, MPI_Request& request) {
  int done = 0;
  for (MPI_Test(&request, &done, MPI_STATUS_IGNORE); !done;
       MPI_Test(&request, &done, MPI_STATUS_IGNORE))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

// Runs `step` here, then every rank learns whether any rank failed (a collective, so it is also
// the barrier between phases). On a failure every rank leaves: the failing rank with its own
// exception (printed by main) unless the root failed too (then only the root prints: the same
// input gives the same error everywhere); the root, if it did not fail, names the failing rank.
template <class Step>
void agreed(const MpiSession& mpi, Step&& step) {
  int code = 0;  // 0 ok, 2 InputError, 3 any other exception (main's exit statuses)
  std::exception_ptr failure;
  try {
    step();
  } catch (const InputError&) {
    code = 2;
    failure = std::current_exception();
  } catch (...) {
    code = 3;
    failure = std::current_exception();
  }
  struct {
    int code, rank;
  } mine{code, mpi.rank()}, worst{0, 0};
  MPI_Request request;
  wait_for(MPI_Iallreduce(&mine, &worst, 1, MPI_2INT, MPI_MAXLOC, MPI_COMM_WORLD, &request),
           request);  // the lowest failing rank
  int root_code = code;
  MPI_Bcast(&root_code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (worst.code == 0) return;
  if (failure && (mpi.root() || root_code == 0)) std::rethrow_exception(failure);
  if (mpi.root())
    fmt::print(stderr, "esv: error: MPI rank {} stopped (see its own message); nothing merged\n",
               worst.rank);
  throw QuietStop{failure ? code : worst.code};
}

// Threads per rank when --threads is not given: OMP_NUM_THREADS if set; else the cores the
// launcher bound this rank to (when that is fewer than the node's); else the node's cores shared
// evenly among the ranks on this node. On this 2-core machine, 2 ranks get 1 thread each.
int default_threads();

// The end of a distributed command on every rank: prints this rank's own error (`error`, may be
// null; a QuietStop carries its status and was printed elsewhere), flushes, and returns the root's
// status on every rank (a collective every rank reaches, so none waits for ever). Printed here,
// not by main after MPI_Finalize: once one rank exits non-zero, mpirun kills the others, which
// would lose their unprinted message and buffered stdout.
int finish_on_every_rank(std::exception_ptr error, int status);

}  // namespace esv::dist
