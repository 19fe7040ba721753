// engine/dist: how a distributed campaign shares its cases among ranks and merges the ranks'
// folders. Runs the real runner on a fake evaluator, no MPI needed: the MPI driver
// (engine/cli/mpi_run.cpp) only adds the collectives around these steps.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/input_error.h"
#include "dist/rank_share.h"
#include "dist/result_parts.h"
#include "mc/runner.h"
#include "results/cases_csv.h"
#include "test_mc_fake_evaluator.h"
#include "test_mc_specs.h"

using namespace esv;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("esv_dist_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

RunOptions part_options(const std::string& dir) {
  RunOptions o;
  o.out_dir = dir;
  o.epsilon = 0.25;
  o.threads = 1;
  o.resume = true;  // as mpi_run.cpp does: a part may already hold rows
  o.progress = ProgressMode::Never;
  o.summary.max_replicates = 200;
  return o;
}

// What every rank of a distributed run does, one rank after the other.
void run_ranks(const CampaignSpec& spec, const fs::path& dir, CaseRange range, int ranks) {
  const auto missing = missing_ranges(range, done_ids(spec, result_parts(dir.string())));
  const auto eval = [&](const Case& c) { return test::fake_evaluate(spec, c, false); };
  for (int k = 0; k < ranks; ++k)
    for (const CaseRange& r : rank_slice(missing, k, ranks))
      run_campaign(spec, r, eval, part_options(rank_part_dir(dir.string(), k)));
}

std::vector<std::int64_t> ids_of(const std::vector<CaseRange>& rs) {
  std::vector<std::int64_t> ids;
  for (const auto& r : rs)
    for (auto i = r.begin; i < r.end; ++i) ids.push_back(i);
  return ids;
}

}  // namespace

TEST_CASE("rank slices tile the missing ids in order, near-equal", "[dist]") {
  const std::set<std::int64_t> done{3, 4, 5, 9, 17, 40};
  const auto missing = missing_ranges({2, 20}, done);
  CHECK(ids_of(missing) ==
        std::vector<std::int64_t>{2, 6, 7, 8, 10, 11, 12, 13, 14, 15, 16, 18, 19});
  for (int ranks : {1, 2, 3, 5, 13, 20}) {
    std::vector<std::int64_t> all;
    for (int k = 0; k < ranks; ++k) {
      const auto s = ids_of(rank_slice(missing, k, ranks));
      const auto expect = static_cast<std::size_t>(13 * (k + 1) / ranks - 13 * k / ranks);
      CHECK(s.size() == expect);  // sizes differ by at most one
      all.insert(all.end(), s.begin(), s.end());
    }
    CHECK(all == ids_of(missing));  // disjoint, complete, increasing
  }
  // A fresh run: rank k gets one contiguous block.
  const auto fresh = rank_slice(missing_ranges({0, 10}, {}), 1, 3);
  REQUIRE(fresh.size() == 1);
  CHECK((fresh[0].begin == 3 && fresh[0].end == 6));
  CHECK(missing_ranges({0, 3}, {0, 1, 2}).empty());
  CHECK_THROWS(rank_slice(missing, 3, 3));
}

TEST_CASE("dist: 3 ranks merge to the single run; a lost part resumes on 2 ranks", "[dist]") {
  auto spec = test::example_3_3_uncertain(90);
  spec.plant.H_bar = Eigen::Matrix2d{{-2.0, -1.0}, {-1.0, -0.7}};  // some outside-assumption cases
  const auto eval = [&](const Case& c) { return test::fake_evaluate(spec, c, false); };
  const fs::path single = fresh_dir("single"), dir = fresh_dir("ranks");
  auto so = part_options(single.string());
  so.resume = false;
  const auto one = run_campaign(spec, {0, 90}, eval, so);

  prepare_parts_folder(dir.string(), false, false);
  run_ranks(spec, dir, {0, 90}, 3);
  auto merged = merge_parts(spec, dir.string(), {0, 90}, {{"ranks", 3}}, so.summary);
  CHECK(merged["complete"] == true);
  CHECK(merged["statistics"].dump() == one.summary["statistics"].dump());
  CHECK(read_cases_csv((dir / "cases.csv").string(), 2).rows.size() == 90);

  // Without --resume or --force the folder is refused; a lost rank: rank-1's rows after the
  // 10th are gone, and the earlier merge with them.
  CHECK_THROWS_AS(prepare_parts_folder(dir.string(), false, false), InputError);
  fs::remove(dir / "cases.csv");
  {
    const fs::path csv = dir / "rank-1" / "cases.csv";
    std::ifstream in(csv);
    std::string line, kept;
    // identity line, header, 10 rows
    for (int k = 0; k < 12 && std::getline(in, line); ++k) kept += line + "\n";
    in.close();
    std::ofstream(csv, std::ios::trunc) << kept << "17,torn";  // plus half a row
  }
  const auto before = done_ids(spec, result_parts(dir.string()));
  CHECK(before.size() == 70);
  auto partial = merge_parts(spec, dir.string(), {0, 90}, {}, so.summary);
  CHECK(partial["complete"] == false);
  CHECK(partial["statistics"].dump() != one.summary["statistics"].dump());  // the check can fail

  run_ranks(spec, dir, {0, 90}, 2);  // resumed with another rank count
  merged = merge_parts(spec, dir.string(), {0, 90}, {}, so.summary);
  CHECK(merged["complete"] == true);
  CHECK(merged["statistics"].dump() == one.summary["statistics"].dump());
  CHECK(read_cases_csv((dir / "cases.csv").string(), 2).rows.size() == 90);

  prepare_parts_folder(dir.string(), false, true);  // --force clears parts and merge
  CHECK(result_parts(dir.string()).empty());
  fs::remove_all(single);
  fs::remove_all(dir);
}
