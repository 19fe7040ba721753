// engine/map/map_runner.h, map_frontier.h: a 1-D map whose frontier is known analytically, and
// maps identical for any thread count and after a resume.
//
// The loop: Corollary 2, h = 2 exactly, k = -0.5 (δ = |k| h = 1), Q* = 0, no delay perturbation
// (μ = 0), ε = 0.05. Its average is dθ̃/dt = -δ θ̃(t - D̄), D̄ = D^in + D, stable iff δ D̄ < π/2,
// so over D = plant.output_delay the empirical frontier must lie at π/(2δ) - D^in within the grid
// spacing, while Corollary 2's δ D_M < 1/e certifies only up to 1/(e δ) - D^in.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/input_error.h"
#include "io/campaign_file.h"
#include "map/map_csv.h"
#include "map/map_frontier.h"
#include "map/map_grid.h"
#include "map/map_runner.h"

using namespace esv;
using namespace esv::map;
namespace fs = std::filesystem;

namespace {

constexpr const char* kCampaign = R"(
version = 1
name = "delay_frontier"
[plant]
theta_lo = [0.0]
theta_hi = [1.0]
Q_M = 0.0
h_m = 2.0
h_M = 2.0
output_delay = 1.0
input_delays = [0.05]
mu = 0.0
[algorithm]
dither = "sine"
gains = [-0.5]
amplitudes = [0.1]
epsilon = 0.05
[guarantee]
theorem = "corollary2"
sigma0 = [0.5]
sigma = [5.0]
[simulation]
horizon = 80.0
steps_per_period = 32
theta_hat0 = [0.5]
[simulation.delay]
kind = "none"
[sampling]
seed = 7
)";

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("esv_map_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

nlohmann::json without_run(const fs::path& p) {
  auto j = nlohmann::json::parse(slurp(p));
  j.erase("run");
  return j;
}

struct Fixture {
  CampaignSpec spec = parse_campaign(kCampaign, "delay_frontier.toml");
  MapGrid grid = make_grid({parse_axis("plant.output_delay=0.2:2:37", spec, "--x")}, spec);
  MapOptions options(const fs::path& dir, int threads) const {
    MapOptions o;
    o.out_dir = dir.string();
    o.cases = 4;
    o.threads = threads;
    o.progress = Progress::Never;
    return o;
  }
};

}  // namespace

TEST_CASE("map: the delay frontier of the averaged loop is found within the grid spacing",
          "[map]") {
  Fixture f;
  const fs::path dir = fresh_dir("frontier");
  const MapReport rep = run_map(f.spec, f.grid, f.options(dir, 2));
  const auto& line = rep.json["frontier"]["x"][0];
  const auto& up = line["empirical"]["upper"];
  const double spacing = 0.05, d_in = 0.05, delta = 1.0;
  const double exact = M_PI / (2 * delta) - d_in;  // 1.5208
  INFO(line.dump(2));
  REQUIRE(line["empirical"]["exists"].get<bool>());
  CHECK(line["empirical"]["lower"]["censored"].get<bool>());  // convergent from the grid's start
  CHECK_FALSE(up["censored"].get<bool>());
  CHECK(std::abs(up["value"].get<double>() - exact) < spacing);
  CHECK(up["next"].get<double>() > exact);
  // Corollary 2's delay condition: |k| h_M D_M = 1/e at D = 1/(e |k| h_M) - D^in (μ = 0).
  CHECK(line["delay_condition"].get<double>() == Approx(1.0 / (std::exp(1.0) * 1.0) - d_in));
  CHECK(line["ratio_to_delay_condition"].get<double>() > 4.0);  // π/2 vs 1/e, less D^in
  fs::remove_all(dir);
}

TEST_CASE("map: identical for any thread count and after a resume", "[map]") {
  Fixture f;
  const fs::path one = fresh_dir("t1"), two = fresh_dir("t2");
  run_map(f.spec, f.grid, f.options(one, 1));
  run_map(f.spec, f.grid, f.options(two, 2));
  const std::string csv = slurp(one / "map.csv");
  CHECK(csv == slurp(two / "map.csv"));
  CHECK(without_run(one / "map.json") == without_run(two / "map.json"));

  // A SIGKILL mid-map leaves the header, some rows in completion order and a torn last row.
  std::istringstream lines(csv);
  std::string l, cut;
  for (int k = 0; k < 2 + 10 && std::getline(lines, l); ++k) cut += l + "\n";
  std::getline(lines, l);
  std::getline(lines, l);  // skip one: the points done need not be the first ones
  cut += l + "\n";
  std::getline(lines, l);
  cut += l.substr(0, l.size() / 2);
  { std::ofstream(two / "map.csv", std::ios::binary | std::ios::trunc) << cut; }
  MapOptions resume = f.options(two, 2);
  resume.resume = true;
  const MapReport rep = run_map(f.spec, f.grid, resume);
  CHECK(rep.resumed == 11);
  CHECK(slurp(two / "map.csv") == csv);
  CHECK(without_run(two / "map.json") == without_run(one / "map.json"));

  // An existing map without --resume/--force, and a resume of another design, are refused.
  CHECK_THROWS_AS(run_map(f.spec, f.grid, f.options(two, 2)), InputError);
  const MapGrid other =
      make_grid({parse_axis("plant.output_delay=0.2:2:5", f.spec, "--x")}, f.spec);
  CHECK_THROWS_WITH(run_map(f.spec, other, resume), Catch::Contains("another map"));
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST_CASE("map frontiers: runs, edges, censoring, a one-point run", "[map]") {
  Fixture f;
  const MapAxis& axis = f.grid.axes[0];
  std::vector<CsvRow> rows(4);
  const int conv[] = {1, 1, 0, 1}, cert[] = {1, 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    rows[k].field["convergent"] = std::to_string(conv[k]);
    rows[k].field["certified"] = std::to_string(cert[k]);
    rows[k].field["delay_product"] = std::to_string(0.2 * k);  // 1/e between k = 1 and 2
  }
  const std::vector<const CsvRow*> line{&rows[0], &rows[1], &rows[2], &rows[3]};
  const nlohmann::json j = line_frontier(line, {1.0, 2.0, 3.0, 4.0}, axis, 4);
  CHECK(j["empirical"]["upper"]["value"] == 2.0);
  CHECK(j["empirical"]["upper"]["next"] == 3.0);
  CHECK(j["empirical"]["lower"]["censored"] == true);
  CHECK(j["certified_grid"]["exists"] == true);  // one point is a run
  CHECK(j["certified_grid"]["upper"]["value"] == 1.0);
  CHECK(j["delay_condition"].get<double>() == Approx(2.0 + (std::exp(-1.0) - 0.2) / 0.2));
  CHECK(j["ratio_to_delay_condition"].get<double>() ==
        Approx(2.0 / j["delay_condition"].get<double>()));
}
