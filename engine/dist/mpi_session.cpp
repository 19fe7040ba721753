#include "dist/mpi_session.h"

#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace esv::dist {

int default_threads() {
  if (std::getenv("OMP_NUM_THREADS")) return omp_get_max_threads();
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int local = 1;
  MPI_Comm_size(node, &local);
  MPI_Comm_free(&node);
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  const int cores = online > 0 ? static_cast<int>(online) : 1;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int bound = CPU_COUNT(&set);
    if (bound > 0 && bound < cores) return bound;
  }
  return std::max(1, cores / std::max(1, local));
}

int finish_on_every_rank(std::exception_ptr error, int status) {
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const QuietStop& stop) {
      status = stop.status;
    } catch (const InputError& e) {
      status = 2;
      fmt::print(stderr, "esv: error: {}\n", e.what());
    } catch (const std::exception& e) {
      status = 3;
      fmt::print(stderr, "esv: internal error: {}\n", e.what());
    } catch (...) {
      status = 3;
      fmt::print(stderr, "esv: internal error: unknown exception\n");
    }
  }
  std::fflush(stdout);
  std::fflush(stderr);
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return status;
}

}  // namespace esv::dist
