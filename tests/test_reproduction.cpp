// The reproduction report: its precision helpers, and the status of every printed number (so a
// change in the engine that flips an entry, either way, fails here).
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "bounds/paper_examples.h"
#include "bounds/reproduction.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"

using namespace esv;

TEST_CASE("printed precision helpers", "[reproduction]") {
  CHECK(printed_quantum("0.74") == Approx(0.01));
  CHECK(printed_quantum("2.7e-4") == Approx(1e-5));
  CHECK(printed_quantum("392.70") == Approx(0.01));
  CHECK(printed_quantum("2") == Approx(1.0));
  CHECK(rounds_to(0.7449, "0.74"));
  CHECK_FALSE(rounds_to(0.7476, "0.74"));
  CHECK(truncates_to(0.7476, "0.74"));
  CHECK(rounds_to(2.66e-4, "2.7e-4"));
  CHECK_FALSE(rounds_to(2.64e-4, "2.7e-4"));
}

TEST_CASE("reproduction statuses", "[reproduction]") {
  const auto rows = reproduce_paper([](const std::string& n) { return paper_example(n); });
  std::map<std::string, int> count;
  for (const auto& r : rows) {
    ++count[to_string(r.status)];
    if (r.status == ReproductionStatus::Differs) CHECK_FALSE(r.cause.empty());
  }
  CHECK(count["matches"] == 34);
  CHECK(count["differs"] == 35);
  CHECK(count["input"] == 17);
  CHECK(count["other work"] == 4);
  auto find = [&](const std::string& ex, const std::string& label, const std::string& table = "") {
    for (const auto& r : rows)
      if (r.ref.example == ex && r.ref.label == label && (table.empty() || r.ref.table == table))
        return r;
    FAIL("no row " << ex << " " << label);
    return rows.front();
  };
  CHECK(find("ex3_1_corollary2", "epsilon*").cause.find("truncated") != std::string::npos);
  CHECK(find("ex3_1_corollary2", "UB").cause.find("unrounded epsilon*") != std::string::npos);
  CHECK(find("ex3_3_uncertain", "epsilon*").cause.find("decimal slip") != std::string::npos);
  CHECK(find("ex4_3_known", "delta1").cause.find("decimal slip") != std::string::npos);
  CHECK(find("ex4_3_known", "epsilon*").cause.find("not established") != std::string::npos);
  CHECK(find("ex3_3_known", "B1", "Table 3").cause.find("round 3") != std::string::npos);
  CHECK(find("ex3_3_known", "B1", "eq16").cause.find("printed arithmetic is right") !=
        std::string::npos);
  CHECK(find("ex4_1_115_theorem2", "delta/D/epsilon*/omega*/UB").status ==
        ReproductionStatus::Matches);
  const std::string md = reproduction_markdown(rows, "test");
  CHECK(md.find("## Table 6") != std::string::npos);
}

TEST_CASE("results/paper/REPRODUCTION.md is what the committed campaigns give, byte for byte",
          "[reproduction]") {
  // As `esv reproduce` writes it (engine/cli/reproduce_command.cpp): a change of the channel
  // rules, of a paper campaign's U or of any formula that moves a printed digit fails here.
  const std::string dir = std::string(ESV_SOURCE_DIR "/campaigns/paper/");
  const auto rows =
      reproduce_paper([&](const std::string& name) { return load_campaign(dir + name + ".toml"); });
  std::ifstream in(std::string(ESV_SOURCE_DIR "/results/paper/REPRODUCTION.md"), std::ios::binary);
  REQUIRE(in);
  std::stringstream committed;
  committed << in.rdbuf();
  CHECK(reproduction_markdown(rows, "campaigns/paper/*.toml") == committed.str());
  // ... and the C++ builders (paper_examples.cpp, the paper's U included) give the same report.
  const auto built = reproduce_paper([](const std::string& n) { return paper_example(n); });
  CHECK(reproduction_markdown(built, "campaigns/paper/*.toml") == committed.str());
}
