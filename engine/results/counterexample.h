// Counterexample files: a violating or diverging case saved as JSON with everything needed to
// rerun it (`esv simulate --replay FILE`): the campaign's seed, the case id, ε and the drawn
// truth itself, so a replay does not even need the sampler to agree.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/campaign_spec.h"
#include "core/case.h"
#include "judge/case_result.h"

namespace esv {

struct Counterexample {
  std::string campaign;
  std::string source_file;  // campaign file it came from
  std::uint64_t seed = 0;
  std::int64_t id = -1;
  double epsilon = 0.0;
  std::optional<double> horizon;  // simulation.horizon it ran to (none in older files)
  Case drawn;
  CaseStatus status = CaseStatus::Violation;
  double worst_ratio = 0.0, worst_time = 0.0;
  int worst_coordinate = -1;  // 0-based
  std::string note;
};

// The case block of a counterexample file (everything that defines the case but its id): also
// what falsify.json and outside.json write for a case.
nlohmann::json case_json(const Case& c);

// Writes <dir>/case_<id>.json (dir must exist); returns the path.
std::string write_counterexample(const std::string& dir, const CampaignSpec& spec, double epsilon,
                                 const CaseResult& r);
// Throws InputError(path, key, reason) for a missing or malformed file.
Counterexample read_counterexample(const std::string& path);

}  // namespace esv
