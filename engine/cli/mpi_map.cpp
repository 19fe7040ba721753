// `esv map` under an MPI launcher (compiled only with ESV_WITH_MPI). Every rank resolves the
// campaign and the grid; rank 0 holds the folder's lock and prepares it; every rank reads the
// same parts (map/map_parts.h) and takes the points still to do round-robin (point k of the
// missing list to rank k mod N: neighbouring points cost alike, so each rank gets its share of the
// slow small-ε end); rank k streams its rows to DIR/rank-<k>/map.csv with run_map; after every
// rank finished, rank 0 merges the parts into DIR/map.csv and writes DIR/map.json, the same files
// a single-process map writes. A failure on any rank stops every rank at the next agreement.
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <set>
#include <vector>

#include "cli/map_setup.h"
#include "cli/mpi_session.h"
#include "dist/result_parts.h"
#include "map/map_parts.h"
#include "results/folder_lock.h"

namespace esv::cli {

namespace fs = std::filesystem;

int map_distributed(const MapCommandOptions& opt) {
  MpiSession mpi;
  int status = 0;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    PreparedMap p;
    agreed(mpi, [&] { p = prepare_map(opt); });
    const std::string dir = p.options.out_dir;
    const int n = static_cast<int>(p.spec.algorithm.gains.size());
    const std::string identity = map::map_identity(p.spec, p.grid, p.options);
    std::optional<FolderLock> lock;  // rank 0 holds the folder; every rank writes its own part
    agreed(mpi, [&] {
      if (!mpi.root()) return;
      lock.emplace(FolderLock::acquire(dir, p.out_key));
      claim_map_folder(opt, p);
      map::prepare_map_parts_folder(dir, opt.resume, opt.force);
    });

    std::vector<std::int64_t> mine;
    std::int64_t resumed = 0;
    agreed(mpi, [&] {
      const std::set<std::int64_t> done = map::map_points_done(dir, identity, n);
      resumed = static_cast<std::int64_t>(done.size());
      std::int64_t k = 0;
      for (std::int64_t pt = 0; pt < p.grid.size(); ++pt)
        if (!done.count(pt) && k++ % mpi.size() == mpi.rank()) mine.push_back(pt);
    });

    map::MapOptions part = p.options;
    part.out_dir = rank_part_dir(dir, mpi.rank());
    part.resume = true;  // a part may hold rows of an earlier run (kept, never rerun)
    part.force = false;
    part.threads = opt.threads > 0 ? opt.threads : default_threads();
    part.only_points = mine;
    part.summarise = false;
    if (!mpi.root()) part.progress = map::Progress::Never;  // one progress line: rank 0's share
    long long evaluated = 0;
    int interrupted = 0;
    agreed(mpi, [&] {
      const map::MapReport rep = map::run_map(p.spec, p.grid, part);
      evaluated = rep.evaluated;
      interrupted = rep.interrupted;
    });
    long long evaluated_all = 0;
    int interrupted_any = 0;
    MPI_Allreduce(&evaluated, &evaluated_all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&interrupted, &interrupted_any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);

    agreed(mpi, [&] {
      if (!mpi.root()) return;
      const map::MapCsvFile back = map::merge_map_parts(dir, identity, n);
      map::MapReport rep;
      rep.evaluated = evaluated_all;
      rep.resumed = resumed;
      rep.interrupted = interrupted_any != 0;
      rep.wall_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // Not reproducible by nature (clock, machine, rank count): kept apart.
      const nlohmann::json run = {
          {"evaluated_now", rep.evaluated}, {"interrupted", rep.interrupted},
          {"resumed", rep.resumed},         {"ranks", mpi.size()},
          {"threads", part.threads},        {"wall_seconds", rep.wall_seconds}};
      rep.json = map::summarise_map(p.spec, p.grid, p.options, back, run);
      std::error_code ec;
      fs::copy_file(opt.file, fs::path(dir) / "campaign.toml", fs::copy_options::overwrite_existing,
                    ec);
      status = report_map(p, rep);
    });
  } catch (...) {
    return finish_on_every_rank(std::current_exception(), status);
  }
  return finish_on_every_rank(nullptr, status);
}

}  // namespace esv::cli
