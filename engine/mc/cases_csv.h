// cases.csv: one row per case, written as the campaign runs (flushed after every row so that a
// SIGKILL loses at most the row being written), and read back for --resume and for the summary.
// Doubles are written with %.17g, so a value read back is bitwise the value written and a summary
// recomputed from the file equals the one computed in memory.
//
// Columns (n = dimension, i = 1..n, H row-major):
//   id, tag, status, theta_star_i, Q_star, H_ij, theta_hat0_i, delay_kind, delay_amplitude,
//   delay_nu, delay_phi, delay_min_dwell, delay_max_dwell, delay_levels, delay_seed,
//   worst_ratio, worst_coordinate, worst_time, worst_theta_ratio, min_margin,
//   tail_max_i, omega_i, tail_bound_i, refined_ub_i, conservatism_i, conservatism_refined_i,
//   decay_rate_i, delta_i, amplitude_i, refined_ub_over_amplitude_i, omega_over_amplitude_i,
//   amplitude_status_i, audit_error, note   (amplitude: mc/asymptotic_amplitude.h; nan unless
//   its status is `converged`)
// Text fields (tag, note) have commas, quotes and line breaks replaced by spaces.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "mc/case_result.h"

namespace esv {

std::string cases_csv_header(int n);
std::string format_case_row(const CaseResult& r, int n);  // one line, with its '\n'

struct CasesFile {
  std::vector<CaseResult> rows;    // in file order
  std::uintmax_t valid_bytes = 0;  // length of the header and the complete rows
  bool torn_tail = false;          // a last line without '\n' or unparsable (cut by a kill)
};

// Reads a cases.csv of dimension n. A torn last line is dropped and reported; a bad line before
// the last, or a header of another shape, throws InputError(path, ...).
CasesFile read_cases_csv(const std::string& path, int n);

// Appends rows to cases.csv. open_new writes the header (replacing any file); open_resume cuts the
// file to `valid_bytes` (dropping a torn line) and appends after it.
class CasesCsvWriter {
 public:
  static CasesCsvWriter open_new(const std::string& path, int n);
  static CasesCsvWriter open_resume(const std::string& path, int n, std::uintmax_t valid_bytes);
  CasesCsvWriter(CasesCsvWriter&& other) noexcept;
  CasesCsvWriter& operator=(CasesCsvWriter&&) = delete;
  ~CasesCsvWriter();
  void write(const CaseResult& r);  // one row, then fflush; throws std::runtime_error on failure

 private:
  CasesCsvWriter(std::FILE* f, int n, std::string path) : f_(f), n_(n), path_(std::move(path)) {}
  std::FILE* f_;
  int n_;
  std::string path_;
};

}  // namespace esv
