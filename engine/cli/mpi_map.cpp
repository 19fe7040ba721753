// `esv map` under an MPI launcher (compiled only with ESV_WITH_MPI), in the distributed frame
// (dist/mpi_driver.h). Every rank resolves the campaign and the grid; rank 0 holds the folder's
// lock and prepares it; every rank reads the same parts (map/map_parts.h) and takes the points
// still to do round-robin (point k of the missing list to rank k mod N: neighbouring points cost
// alike, so each rank gets its share of the slow small-ε end); rank k streams its rows to
// DIR/rank-<k>/map.csv with run_map; after every rank finished, rank 0 merges the parts into
// DIR/map.csv and writes DIR/map.json, the same files a single-process map writes.
#include <filesystem>
#include <set>
#include <vector>

#include "cli/map_setup.h"
#include "dist/mpi_driver.h"
#include "dist/result_parts.h"
#include "map/map_parts.h"

namespace esv::cli {

namespace {

namespace fs = std::filesystem;

class DistributedMap final : public dist::DistributedCommand {
 public:
  explicit DistributedMap(const MapCommandOptions& opt) : opt_(opt) {}

  void prepare() override {
    p_ = prepare_map(opt_);
    n_ = static_cast<int>(p_.spec.algorithm.gains.size());
    identity_ = map::map_identity(p_.spec, p_.grid, p_.options);
  }
  std::string folder() const override { return p_.options.out_dir; }
  std::string folder_key() const override { return p_.out_key; }

  void prepare_folder() override {
    claim_map_folder(opt_, p_);
    map::prepare_map_parts_folder(folder(), opt_.resume, opt_.force);
  }

  void plan(const dist::MpiSession& mpi) override {
    const std::set<std::int64_t> done = map::map_points_done(folder(), identity_, n_);
    resumed_ = static_cast<std::int64_t>(done.size());
    std::vector<std::int64_t> mine;
    std::int64_t k = 0;
    for (std::int64_t pt = 0; pt < p_.grid.size(); ++pt)
      if (!done.count(pt) && k++ % mpi.size() == mpi.rank()) mine.push_back(pt);
    part_ = p_.options;
    part_.out_dir = rank_part_dir(folder(), mpi.rank());
    part_.resume = true;  // a part may hold rows of an earlier run (kept, never rerun)
    part_.force = false;
    part_.threads = opt_.threads > 0 ? opt_.threads : dist::default_threads();
    part_.only_points = mine;
    part_.summarise = false;
    if (!mpi.root()) part_.progress = map::Progress::Never;  // one progress line: rank 0's share
  }

  dist::RankWork compute(const dist::MpiSession&) override {
    const map::MapReport rep = map::run_map(p_.spec, p_.grid, part_);
    return {rep.evaluated, rep.interrupted != 0};
  }

  int finish(const dist::MpiSession& mpi, const dist::DistributedTotals& all) override {
    const map::MapCsvFile back = map::merge_map_parts(folder(), identity_, n_);
    map::MapReport rep;
    rep.evaluated = all.evaluated;
    rep.resumed = resumed_;
    rep.interrupted = all.interrupted;
    rep.wall_seconds = seconds_since_start();  // the merge included
    // Not reproducible by nature (clock, machine, rank count): kept apart.
    const nlohmann::json run = {
        {"evaluated_now", rep.evaluated}, {"interrupted", rep.interrupted},
        {"resumed", rep.resumed},         {"ranks", mpi.size()},
        {"threads", part_.threads},       {"wall_seconds", rep.wall_seconds}};
    rep.json = map::summarise_map(p_.spec, p_.grid, p_.options, back, run);
    std::error_code ec;
    fs::copy_file(opt_.file, fs::path(folder()) / "campaign.toml",
                  fs::copy_options::overwrite_existing, ec);
    return report_map(p_, rep);
  }

 private:
  const MapCommandOptions& opt_;
  PreparedMap p_;
  int n_ = 0;
  std::string identity_;
  std::int64_t resumed_ = 0;
  map::MapOptions part_;
};

}  // namespace

int map_distributed(const MapCommandOptions& opt) {
  DistributedMap m(opt);
  return dist::run_distributed_command(m);
}

}  // namespace esv::cli
