// The work-block numbers of a distributed run (dist/work_blocks.h), handed out as ranks ask.
// Compiled only with ESV_WITH_MPI.
#pragma once

#include <mpi.h>

#include "dist/mpi_session.h"

namespace esv::dist {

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

}  // namespace esv::dist
