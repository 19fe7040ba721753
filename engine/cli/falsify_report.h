// `esv report DIR` for a falsify folder (DIR/falsify.json, written by `esv falsify`): re-simulates
// each objective's worst case found by the search and the paper's nominal case (their
// counterexample files) with their envelopes and at half the step, samples their ΔD(t), writes
// DIR/report/falsify_data.json with the CSVs beside it, and runs scripts/report_falsify.py (an
// argument vector, never a shell), which draws the convergence curves (best so far against
// simulations, search and random sampling), the worst ΔD(t) against ±ρ and the worst trajectories
// against their bounds, and writes DIR/report.md or DIR/report.html.
#pragma once

#include <string>

namespace esv::cli {

struct FalsifyReportOptions {
  std::string dir, format = "md", python, campaign;  // campaign: --campaign, or empty
  std::string report_script;                         // scripts/report.py (its folder is used)
  int buckets = 3000;
};

// Returns the exit status (0 written, 2 plotting failed); throws InputError on bad input.
int report_falsify_folder(const FalsifyReportOptions& o);
// The same for a folder of `esv falsify --outside` (DIR/outside.json): report_falsify.py draws
// the break score and the certification against the inflation factor of each bound.
int report_outside_folder(const FalsifyReportOptions& o);

}  // namespace esv::cli
