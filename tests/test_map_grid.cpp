// engine/map/map_key.h, map_grid.h: key paths, ranges, bad input.
#include <catch2/catch.hpp>
#include <string>

#include "core/input_error.h"
#include "io/campaign_file.h"
#include "map/map_grid.h"

using namespace esv;
using namespace esv::map;

namespace {

const CampaignSpec& ex32() {
  static const CampaignSpec s = load_campaign("campaigns/paper/ex3_2_theorem1.toml");
  return s;
}

std::string error_of(const std::string& text, const CampaignSpec& spec = ex32()) {
  try {
    (void)parse_axis(text, spec, "--x");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("map axes: linear and log values with exact ends", "[map]") {
  const MapAxis a = parse_axis("algorithm.epsilon=0.05:2:24", ex32(), "--x");
  REQUIRE(a.values.size() == 24);
  CHECK(a.values.front() == 0.05);
  CHECK(a.values.back() == 2.0);
  CHECK(a.values[1] == Approx(0.05 + 1.95 / 23));
  CHECK(a.spacing(0) == Approx(1.95 / 23));
  const MapAxis l = parse_axis("algorithm.gains[*]=-0.001:-0.1:3:log", ex32(), "--x");
  CHECK(l.values[1] == Approx(-0.01));
  CHECK(l.values[2] == -0.1);
}

TEST_CASE("map keys: entries are 1-based, [*] sets all, * scales all", "[map]") {
  CampaignSpec s = ex32();
  resolve_key("plant.input_delays[2]", s, "--x").apply(s, 3.0);
  CHECK(s.plant.input_delays(0) == 0.5);
  CHECK(s.plant.input_delays(1) == 3.0);
  resolve_key("algorithm.gains[*]", s, "--x").apply(s, -0.01);
  CHECK(s.algorithm.gains(0) == -0.01);
  CHECK(s.algorithm.gains(1) == -0.01);
  s.algorithm.gains(1) = -0.02;
  resolve_key("algorithm.gains*", s, "--x").apply(s, 2.0);
  CHECK(s.algorithm.gains(0) == -0.02);
  CHECK(s.algorithm.gains(1) == -0.04);
  resolve_key("algorithm.amplitudes", s, "--x").apply(s, 0.2);  // bare vector name: every entry
  CHECK(s.algorithm.amplitudes(1) == 0.2);
  resolve_key("algorithm.epsilon", s, "--x").apply(s, 0.125);
  CHECK(*s.algorithm.epsilon == 0.125);
}

TEST_CASE("map keys: h_m and h_M keep the corollaries' H_bar and kappa", "[map]") {
  CampaignSpec s = load_campaign("campaigns/paper/ex3_1_corollary2.toml");
  resolve_key("plant.h_M", s, "--x").apply(s, 5.0);
  CHECK(s.plant.H_bar(0, 0) == 3.0);
  CHECK(s.plant.kappa == 2.0);
}

TEST_CASE("map axes: bad input names the key and the reason", "[map]") {
  CHECK_THAT(error_of("algorithm.epsilno=0.1:1:3"),
             Catch::Contains("unknown map key (did you mean algorithm.epsilon?)"));
  CHECK_THAT(error_of("plant.output_delay=-1:2:3"), Catch::Contains("must be > 0"));
  CHECK_THAT(error_of("algorithm.epsilon=0.1:1:1"), Catch::Contains("N = 1 must be >= 2"));
  CHECK_THAT(error_of("algorithm.epsilon=0.1:1"), Catch::Contains("malformed range"));
  CHECK_THAT(error_of("algorithm.epsilon"), Catch::Contains("malformed"));
  CHECK_THAT(error_of("algorithm.epsilon=0.1:x:3"), Catch::Contains("HI \"x\" is not a finite"));
  CHECK_THAT(error_of("algorithm.epsilon=0.1:1:3:cubic"), Catch::Contains("log or lin"));
  CHECK_THAT(error_of("algorithm.gains[3]=-1:-2:3"), Catch::Contains("outside 1..2 (1-based"));
  CHECK_THAT(error_of("algorithm.gains[0]=-1:-2:3"), Catch::Contains("outside 1..2"));
  CHECK_THAT(error_of("algorithm.gains[*]=-1:1:3"), Catch::Contains("passes through 0"));
  CHECK_THAT(error_of("algorithm.gains*=-1:2:3"), Catch::Contains("scale factor must be > 0"));
  CHECK_THAT(error_of("plant.h_m=1:2:3"), Catch::Contains("only for the 1-D corollaries"));
  CHECK_THAT(error_of("plant.mu=0:1:3:log"), Catch::Contains("one sign"));
  CHECK_THAT(error_of("plant.mu=0.1:0.1:3"), Catch::Contains("equal"));
  const CampaignSpec sampled = load_campaign("campaigns/paper/ex4_2_theorem2.toml");
  CHECK_THAT(error_of("plant.output_delay=1:2:3", sampled), Catch::Contains("no output delay"));
  CHECK(error_of("algorithm.epsilon=0.1:1:3").empty());
}

TEST_CASE("map grids: points, cross-key checks, seeds", "[map]") {
  std::vector<MapAxis> axes{parse_axis("algorithm.epsilon=0.1:0.5:5", ex32(), "--x"),
                            parse_axis("plant.output_delay=1:2:3", ex32(), "--y")};
  const MapGrid g = make_grid(axes, ex32());
  REQUIRE(g.size() == 15);
  CHECK(g.x(7) == Approx(0.3));
  CHECK(g.y(7) == 1.5);
  const CampaignSpec s = g.point_spec(ex32(), 7);
  CHECK(*s.algorithm.epsilon == Approx(0.3));
  CHECK(s.plant.output_delay == 1.5);
  CHECK_THROWS_AS(make_grid({parse_axis("guarantee.sigma0=0.5:2:3", ex32(), "--x")}, ex32()),
                  InputError);  // sigma0 = 1.25 >= sigma = 1
  CHECK_THROWS_AS(
      make_grid({axes[0], parse_axis("algorithm.epsilon=1:2:3", ex32(), "--y")}, ex32()),
      InputError);
  CHECK(point_seed(1, 0) != point_seed(1, 1));
  CHECK(point_seed(1, 0) != point_seed(2, 0));
  CHECK(point_seed(1, 5) == point_seed(1, 5));
}
