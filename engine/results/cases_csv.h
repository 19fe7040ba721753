// cases.csv: one row per case, written as the campaign runs (flushed after every row so that a
// SIGKILL loses at most the row being written), and read back for --resume and for the summary.
// Doubles are written by csv_number (results/row_file.h: 17 digits, `nan`, `inf`), so a value read
// back is bitwise the value written and a summary recomputed from the file equals the one computed
// in memory.
//
// Columns (n = dimension, i = 1..n, H row-major):
//   id, tag, status, theta_star_i, Q_star, H_ij, theta_hat0_i, delay_kind, delay_amplitude,
//   delay_nu, delay_phi, delay_min_dwell, delay_max_dwell, delay_levels, delay_seed,
//   worst_ratio, worst_coordinate, worst_time, worst_theta_ratio, min_margin,
//   tail_max_i, omega_i, tail_bound_i, refined_ub_i, conservatism_i, conservatism_refined_i,
//   decay_rate_i, delta_i, amplitude_i, refined_ub_over_amplitude_i, omega_over_amplitude_i,
//   amplitude_status_i, audit_error, note   (amplitude: judge/asymptotic_amplitude.h; nan unless
//   its status is `converged`)
// Text fields (tag, note) have commas, quotes and line breaks replaced by spaces.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "judge/case_result.h"
#include "results/row_file.h"
#include "results/row_set_identity.h"

namespace esv {

std::string cases_csv_header(int n);
std::string format_case_row(const CaseResult& r, int n);  // one line, with its '\n'

struct CasesFile {
  std::vector<CaseResult> rows;    // in file order, each id once
  std::uintmax_t valid_bytes = 0;  // length of the identity, the header and the complete rows
  bool torn_tail = false;          // a last line without '\n' or unparsable (cut by a kill)
  std::optional<RowSetIdentity> identity;  // its first line; none in files of esv before 0.1.0
  std::int64_t duplicate_rows = 0;         // identical repeats of a row, dropped
};

// Reads a cases.csv of dimension n. A torn last line is dropped and reported; a bad line before
// the last, a header of another shape, or an id with two different rows throws
// InputError(path, ...). An identical repeat of a row is dropped (and counted).
CasesFile read_cases_csv(const std::string& path, int n);

// InputError(path, key, ...) unless `file` carries exactly `expected` (what made its rows).
void require_identity(const CasesFile& file, const RowSetIdentity& expected,
                      const std::string& path, const std::string& key);

// Appends rows to cases.csv. open_new writes the identity line (when given) and the header,
// replacing any file; open_resume cuts the file to `valid_bytes` (dropping a torn line) and
// appends after it (a file cut to nothing is begun anew, with `identity`).
class CasesCsvWriter {
 public:
  static CasesCsvWriter open_new(const std::string& path, int n,
                                 const std::optional<RowSetIdentity>& identity = {});
  static CasesCsvWriter open_resume(const std::string& path, int n, std::uintmax_t valid_bytes,
                                    const std::optional<RowSetIdentity>& identity = {});
  void write(const CaseResult& r);  // one row, then fflush; throws InputError on failure

 private:
  CasesCsvWriter(RowFileWriter file, int n) : file_(std::move(file)), n_(n) {}
  RowFileWriter file_;
  int n_;
};

}  // namespace esv
