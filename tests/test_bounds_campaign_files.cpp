// campaigns/paper/*.toml state the same studies as engine/bounds/paper_examples: same guarantee.
#include <catch2/catch.hpp>
#include <filesystem>

#include "bounds/guarantee.h"
#include "bounds/paper_examples.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"

using namespace esv;

TEST_CASE("paper campaign files match the C++ examples", "[bounds][campaign_files]") {
  for (const auto& name : paper_example_names()) {
    INFO(name);
    const CampaignSpec file = load_campaign(
        (std::filesystem::path(ESV_SOURCE_DIR "/campaigns/paper") / (name + ".toml")).string());
    CHECK(file.name == name);
    const Guarantee a = compute_guarantee(file);
    const Guarantee b = compute_guarantee(paper_example(name));
    CHECK(a.theorem == b.theorem);
    CHECK(a.variant == b.variant);
    CHECK(a.epsilon == b.epsilon);
    CHECK(a.feasible == b.feasible);
    REQUIRE(a.eps_star.has_value() == b.eps_star.has_value());
    if (a.eps_star) CHECK(*a.eps_star == Approx(*b.eps_star).epsilon(1e-12));
    REQUIRE(a.refined_B.has_value() == b.refined_B.has_value());
    if (a.refined_B) CHECK(a.refined_B->isApprox(*b.refined_B, 1e-12));
    if (a.refined_B_theta) CHECK(a.refined_B_theta->isApprox(*b.refined_B_theta, 1e-12));
    CHECK(a.sigma0 == b.sigma0);
    CHECK(a.sigma == b.sigma);
  }
}
