// Falsification metrics as the falsification community reports them (ARCH-COMP): over R
// independent searches (seeds), the falsification rate FR = falsified / R with its two-sided 95%
// Clopper–Pearson interval, and the mean and median number of simulations to the first
// falsification over the falsified runs; for the search and for random sampling side by side.
// A falsification is a value >= 1 of a maximised objective (search/falsify.h first_falsified);
// decay has none (its "applies" is false).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "search/falsify.h"

namespace esv {

struct FalsificationRate {
  std::int64_t runs = 0, falsified = 0;
  double rate = NAN, ci_lo = NAN, ci_hi = NAN;              // FR and its 95% interval
  double mean_simulations = NAN, median_simulations = NAN;  // to the first falsification
};

struct ObjectiveRates {
  Objective objective;
  bool applies = true;  // false for decay: nothing to falsify
  FalsificationRate search, random;
};

// One entry per objective of runs[0] (every run must search the same objectives, in order;
// std::invalid_argument otherwise). Runs without a random baseline leave random.runs = 0.
std::vector<ObjectiveRates> falsification_rates(const std::vector<FalsifyOutcome>& runs);

nlohmann::json falsification_rates_json(const std::vector<ObjectiveRates>& rates,
                                        const std::vector<std::uint64_t>& seeds);
// "tail: falsification rate search 3/4 [0.19, 0.99], 11 sims (median 9); random 1/4 ...".
std::vector<std::string> falsification_rate_lines(const std::vector<ObjectiveRates>& rates);

}  // namespace esv
