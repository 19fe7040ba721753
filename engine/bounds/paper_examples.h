// The paper's example rows (Tables 1-6) as CampaignSpec values, built in C++ so that tests and
// benchmarks need no campaign file. campaigns/paper/<name>.toml states the same studies; a test
// checks that each file gives the same guarantee as its builder here.
#pragma once

#include <string>
#include <vector>

#include "core/campaign_spec.h"

namespace esv {

// Names are the campaign file stems: ex3_1_corollary2, ex3_1_theorem1, ex3_2_theorem1,
// ex3_3_known, ex3_3_uncertain, ex4_1_113_corollary3, ex4_1_113_theorem2, ex4_1_114_corollary3,
// ex4_1_114_theorem2, ex4_1_115_corollary3, ex4_1_115_theorem2, ex4_2_theorem2, ex4_3_known,
// ex4_3_uncertain.
const std::vector<std::string>& paper_example_names();

// The U the paper states for Example 3.3's H̄ (also used in Example 4.3), to its four digits:
// row 1 belongs to h̄_1 = -5.2361, row 2 to h̄_2 = -0.7639.
Eigen::MatrixXd paper_ex3_3_U();

// Throws std::out_of_range for an unknown name.
CampaignSpec paper_example(const std::string& name);

}  // namespace esv
