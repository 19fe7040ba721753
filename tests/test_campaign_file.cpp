// Campaign file reader: a valid file round-trips into CampaignSpec; every kind of bad input is an
// InputError whose one-line message names the file, the key and the reason.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "core/input_error.h"
#include "io/campaign_file.h"
#include "esv_source_dir.h"

namespace {

const std::string kValid = R"(
version = 1
name = "t"
[plant]
theta_lo = [-0.5, -0.5]
theta_hi = [0.5, 0.5]
Q_M = 0.0
H_bar = [[2.0, 0.0], [0.0, 2.0]]
kappa = 0.1
output_delay = 1.0
input_delays = [0.5, 1.0]
mu = 0.005
[algorithm]
dither = "sine"
gains = [-0.003, -0.003]
amplitudes = [0.3, 0.3]
epsilon = 0.25
[guarantee]
theorem = "theorem1"
sigma0 = [0.5, 0.5]
sigma = [1.0, 1.0]
[simulation]
horizon = 100.0
theta_hat0 = [0.5, -0.5]
[simulation.delay]
kind = "sine"
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

// Parses `text`, requires an InputError, returns its message.
std::string error_of(const std::string& text) {
  try {
    esv::parse_campaign(text, "bad.toml");
  } catch (const esv::InputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find('\n') == std::string::npos);
    CHECK(msg.rfind("bad.toml", 0) == 0);
    return msg;
  }
  FAIL("no InputError was thrown");
  return {};
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("a valid campaign file is read into CampaignSpec", "[io]") {
  const auto s = esv::parse_campaign(kValid, "ok.toml");
  CHECK(s.plant.n == 2);
  CHECK(s.plant.kappa == 0.1);
  CHECK(s.plant.input_delays(1) == 1.0);
  CHECK(s.algorithm.epsilon.value() == 0.25);
  CHECK(s.guarantee.theorem == esv::Theorem::Theorem1);
  CHECK(s.guarantee.variant == esv::FormulaVariant::Proof);  // the default
  CHECK(s.simulation.theta_star.isZero());                   // box centre by default
  CHECK(s.simulation.theta_hat0(1) == -0.5);
  CHECK(s.simulation.delay.kind == esv::DelayProfileKind::Sine);
}

TEST_CASE("bad input: malformed TOML names the line", "[io][bad-input]") {
  const auto msg = error_of(replace(kValid, "kappa = 0.1", "kappa = = 0.1"));
  CHECK(contains(msg, "malformed TOML at line 9"));
}

TEST_CASE("bad input: unknown key, with a suggestion", "[io][bad-input]") {
  const auto msg = error_of(replace(kValid, "kappa = 0.1", "kapa = 0.1"));
  CHECK(contains(msg, "plant.kapa: unknown key (did you mean \"kappa\"?)"));
  CHECK(contains(error_of(replace(kValid, "[sim", "[simu")), "simuulation"));
  CHECK(contains(error_of(kValid + "\n[extra]\nx = 1\n"), "extra: unknown key"));
}

TEST_CASE("bad input: missing key or section", "[io][bad-input]") {
  CHECK(contains(error_of(replace(kValid, "mu = 0.005", "")), "plant.mu: missing (required)"));
  CHECK(contains(error_of(replace(kValid, "version = 1", "")), "version: missing"));
  CHECK(contains(error_of(replace(kValid, "[guarantee]", "[guarantee_x]")), "unknown key"));
}

TEST_CASE("bad input: wrong type", "[io][bad-input]") {
  CHECK(contains(error_of(replace(kValid, "Q_M = 0.0", "Q_M = \"zero\"")),
                 "plant.Q_M: expected a number, got a string"));
  CHECK(contains(error_of(replace(kValid, "gains = [-0.003, -0.003]", "gains = -0.003")),
                 "algorithm.gains: expected an array"));
  CHECK(contains(error_of(replace(kValid, "[-0.003, -0.003]", "[-0.003, \"x\"]")),
                 "element 2 must be a number"));
}

TEST_CASE("bad input: dimension mismatch", "[io][bad-input]") {
  CHECK(contains(error_of(replace(kValid, "input_delays = [0.5, 1.0]", "input_delays = [0.5]")),
                 "plant.input_delays: has 1 entries but the study has n = 2"));
  CHECK(contains(error_of(replace(kValid, "[[2.0, 0.0], [0.0, 2.0]]", "[[2.0]]")),
                 "plant.H_bar: is 1x1"));
  CHECK(contains(error_of(replace(kValid, "[[2.0, 0.0], [0.0, 2.0]]", "[[2.0, 0.0], [0.0]]")),
                 "row 2 has 1 entries"));
}

TEST_CASE("bad input: NaN and infinity", "[io][bad-input]") {
  CHECK(contains(error_of(replace(kValid, "kappa = 0.1", "kappa = nan")),
                 "plant.kappa: must be finite"));
  CHECK(contains(error_of(replace(kValid, "sigma = [1.0, 1.0]", "sigma = [1.0, inf]")),
                 "guarantee.sigma: must be finite"));
}

TEST_CASE("bad input: out-of-range values", "[io][bad-input]") {
  CHECK(contains(error_of(replace(kValid, "kappa = 0.1", "kappa = -0.1")), "plant.kappa: must be >= 0"));
  CHECK(contains(error_of(replace(kValid, "amplitudes = [0.3, 0.3]", "amplitudes = [0.3, 0.0]")),
                 "algorithm.amplitudes: entry 2 is 0"));
  CHECK(contains(error_of(replace(kValid, "sigma = [1.0, 1.0]", "sigma = [1.0, 0.5]")),
                 "guarantee.sigma: entry 2 must exceed sigma0"));
  CHECK(contains(error_of(replace(kValid, "input_delays = [0.5, 1.0]", "input_delays = [0.5, 0.0]")),
                 "plant.input_delays: entry 2 must be > 0"));
  CHECK(contains(error_of(replace(kValid, "output_delay = 1.0", "output_delay = -1.0")),
                 "plant.output_delay: must be > 0"));
  CHECK(contains(error_of(replace(kValid, "horizon = 100.0", "horizon = 0.0")),
                 "simulation.horizon: must be > 0"));
  CHECK(contains(error_of(replace(kValid, "epsilon = 0.25", "epsilon = 0.25\nq = 2")),
                 "algorithm.q: give either epsilon or q"));
  CHECK(contains(error_of(replace(kValid, "kind = \"sine\"", "kind = \"chirp\"")),
                 "simulation.delay.kind: unknown value \"chirp\""));
  CHECK(contains(error_of(replace(kValid, "version = 1", "version = 2")), "unsupported version 2"));
  CHECK(contains(error_of(replace(kValid, "theta_hat0 = [0.5, -0.5]", "theta_star = [0.9, 0.0]")),
                 "simulation.theta_star: entry 1 = 0.9 is outside the assumed box"));
}

TEST_CASE("bad input: a result applied outside its setting", "[io][bad-input]") {
  CHECK(contains(error_of(replace(kValid, "dither = \"sine\"", "dither = \"square\"")),
                 "algorithm.dither: theorem1 needs the sine dither"));
  CHECK(contains(error_of(replace(kValid, "theorem = \"theorem1\"", "theorem = \"corollary2\"")),
                 "corollary2 is for n = 1"));
  CHECK(contains(error_of(replace(kValid, "[[2.0, 0.0], [0.0, 2.0]]", "[[2.0, 1.0], [0.0, 2.0]]")),
                 "plant.H_bar: must be symmetric"));
}

TEST_CASE("a missing file is an InputError, not a crash", "[io][bad-input]") {
  CHECK_THROWS_WITH(esv::load_campaign("/nonexistent/x.toml"),
                    Catch::Contains("/nonexistent/x.toml: no such file"));
}

TEST_CASE("every committed campaign file is valid", "[io]") {
  int files = 0;
  for (const char* dir : {"campaigns/paper", "campaigns/ci"}) {
    const std::filesystem::path root = std::filesystem::path(ESV_SOURCE_DIR) / dir;
    if (!std::filesystem::exists(root)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(root)) {
      if (entry.path().extension() != ".toml") continue;
      INFO(entry.path().string());
      CHECK_NOTHROW(esv::load_campaign(entry.path().string()));
      ++files;
    }
  }
  CHECK(files >= 1);
}
