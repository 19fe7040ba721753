#include "results/cases_csv.h"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "core/input_error.h"
#include "core/input_file.h"
#include "results/row_file.h"

namespace esv {

namespace {

std::string text(const std::string& s) {
  std::string out = s;
  for (char& ch : out)
    if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') ch = ' ';
  return out;
}

const char* levels_name(SwitchingLevels l) {
  return l == SwitchingLevels::Interval ? "interval" : "extremes";
}

// The per-coordinate blocks, in column order.
constexpr const char* kVectorColumns[] = {"tail_max",
                                          "omega",
                                          "tail_bound",
                                          "refined_ub",
                                          "conservatism",
                                          "conservatism_refined",
                                          "decay_rate",
                                          "delta",
                                          "amplitude",
                                          "refined_ub_over_amplitude",
                                          "omega_over_amplitude"};
std::vector<double> CaseResult::*const kVectorMembers[] = {&CaseResult::tail_max,
                                                           &CaseResult::omega,
                                                           &CaseResult::tail_bound,
                                                           &CaseResult::refined_ub,
                                                           &CaseResult::conservatism,
                                                           &CaseResult::conservatism_refined,
                                                           &CaseResult::decay_rate,
                                                           &CaseResult::delta,
                                                           &CaseResult::amplitude,
                                                           &CaseResult::refined_over_amplitude,
                                                           &CaseResult::omega_over_amplitude};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

// Field parsers: false on anything but a whole, valid token.
bool parse(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}
bool parse(const std::string& s, std::int64_t& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}
bool parse(const std::string& s, std::uint64_t& v) {
  if (s.empty() || s[0] == '-') return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtoull(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}
bool parse_kind(const std::string& s, DelayProfileKind& k) {
  for (auto c : {DelayProfileKind::None, DelayProfileKind::Constant, DelayProfileKind::Sine,
                 DelayProfileKind::Square, DelayProfileKind::Switching})
    if (s == to_string(c)) {
      k = c;
      return true;
    }
  return false;
}

bool parse_row(const std::string& line, int n, CaseResult& r) {
  const auto f = split(line);
  if (f.size() != split(cases_csv_header(n)).size()) return false;
  std::size_t k = 0;
  const auto d = [&](double& v) { return parse(f[k++], v); };
  r = CaseResult{};
  Case& c = r.drawn;
  if (!parse(f[k++], r.id)) return false;
  c.id = r.id;
  c.tag = f[k++];
  const auto st = parse_case_status(f[k++]);
  if (!st) return false;
  r.status = *st;
  c.theta_star.resize(n);
  for (int i = 0; i < n; ++i)
    if (!d(c.theta_star(i))) return false;
  if (!d(c.Q_star)) return false;
  c.H.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (!d(c.H(i, j))) return false;
  c.theta_hat0.resize(n);
  for (int i = 0; i < n; ++i)
    if (!d(c.theta_hat0(i))) return false;
  if (!parse_kind(f[k++], c.delay.kind)) return false;
  if (!d(c.delay.amplitude) || !d(c.delay.nu) || !d(c.delay.phi) || !d(c.delay.min_dwell) ||
      !d(c.delay.max_dwell))
    return false;
  const std::string& lv = f[k++];
  if (lv == "interval")
    c.delay.levels = SwitchingLevels::Interval;
  else if (lv == "extremes")
    c.delay.levels = SwitchingLevels::Extremes;
  else
    return false;
  if (!parse(f[k++], c.delay.seed)) return false;
  std::int64_t coord = 0;
  if (!d(r.worst_ratio) || !parse(f[k++], coord) || !d(r.worst_time) || !d(r.worst_theta_ratio) ||
      !d(r.min_margin))
    return false;
  r.worst_coordinate = static_cast<int>(coord);
  for (auto member : kVectorMembers) {
    auto& v = r.*member;
    v.resize(n);
    for (int i = 0; i < n; ++i)
      if (!d(v[i])) return false;
  }
  r.amplitude_status.resize(n);
  for (int i = 0; i < n; ++i)
    if (!parse_amplitude_status(f[k++], r.amplitude_status[i])) return false;
  if (!d(r.audit_error)) return false;
  r.note = f[k++];
  return k == f.size();
}

}  // namespace

std::string cases_csv_header(int n) {
  std::ostringstream h;
  h << "id,tag,status";
  for (int i = 1; i <= n; ++i) h << ",theta_star_" << i;
  h << ",Q_star";
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) h << ",H_" << i << j;
  for (int i = 1; i <= n; ++i) h << ",theta_hat0_" << i;
  h << ",delay_kind,delay_amplitude,delay_nu,delay_phi,delay_min_dwell,delay_max_dwell,"
       "delay_levels,delay_seed,worst_ratio,worst_coordinate,worst_time,worst_theta_ratio,"
       "min_margin";
  for (const char* name : kVectorColumns)
    for (int i = 1; i <= n; ++i) h << ',' << name << '_' << i;
  for (int i = 1; i <= n; ++i) h << ",amplitude_status_" << i;
  h << ",audit_error,note";
  return h.str();
}

std::string format_case_row(const CaseResult& r, int n) {
  const Case& c = r.drawn;
  if (c.theta_star.size() != n || c.H.rows() != n || c.H.cols() != n || c.theta_hat0.size() != n)
    throw std::invalid_argument("format_case_row: drawn case has the wrong dimension");
  std::string s = std::to_string(r.id) + ',' + text(c.tag) + ',' + to_string(r.status);
  const auto add = [&s](double v) { s += ',' + csv_number(v); };
  for (int i = 0; i < n; ++i) add(c.theta_star(i));
  add(c.Q_star);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) add(c.H(i, j));
  for (int i = 0; i < n; ++i) add(c.theta_hat0(i));
  s += ',' + std::string(to_string(c.delay.kind));
  add(c.delay.amplitude);
  add(c.delay.nu);
  add(c.delay.phi);
  add(c.delay.min_dwell);
  add(c.delay.max_dwell);
  s += ',' + std::string(levels_name(c.delay.levels));
  s += ',' + std::to_string(c.delay.seed);
  add(r.worst_ratio);
  s += ',' + std::to_string(r.worst_coordinate);
  add(r.worst_time);
  add(r.worst_theta_ratio);
  add(r.min_margin);
  for (auto member : kVectorMembers) {
    const auto& v = r.*member;
    if (static_cast<int>(v.size()) != n)
      throw std::invalid_argument("format_case_row: a per-coordinate figure has the wrong length");
    for (double x : v) add(x);
  }
  if (static_cast<int>(r.amplitude_status.size()) != n)
    throw std::invalid_argument("format_case_row: amplitude_status has the wrong length");
  for (AmplitudeStatus st : r.amplitude_status) s += ',' + std::string(to_string(st));
  add(r.audit_error);
  s += ',' + text(r.note) + '\n';
  return s;
}

CasesFile read_cases_csv(const std::string& path, int n) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read cases file");
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CasesFile out;
  std::size_t start = 0;  // of the header line
  if (content.rfind(kIdentityPrefix, 0) == 0 ||
      (!content.empty() && kIdentityPrefix.rfind(content, 0) == 0)) {
    const auto nl = content.find('\n');
    if (nl == std::string::npos) {  // killed while writing the identity: nothing was done yet
      out.torn_tail = true;
      return out;
    }
    out.identity = parse_identity_line(std::string_view(content).substr(0, nl));
    if (!out.identity)
      throw InputError(path, "line 1", "unreadable identity line (\"# esv rows: ...\")");
    start = nl + 1;
  }
  const std::string header = cases_csv_header(n);
  const auto first_nl = content.find('\n', start);
  if (first_nl == std::string::npos) {
    // Killed while writing the header: nothing was done yet.
    const std::string part = content.substr(start);
    out.torn_tail = !part.empty();
    if (!part.empty() && header.rfind(part, 0) != 0)
      throw InputError(path, "header", "not a cases.csv of this campaign");
    return out;  // valid_bytes 0: a resume begins the file anew
  }
  if (content.substr(start, first_nl - start) != header)
    throw InputError(path, "header",
                     "columns do not match this campaign (dimension " + std::to_string(n) + ")");
  out.valid_bytes = first_nl + 1;
  std::unordered_map<std::int64_t, std::size_t> seen;  // id -> index in out.rows
  std::size_t pos = first_nl + 1;
  std::int64_t line_no = 1 + (start > 0 ? 1 : 0);
  while (pos < content.size()) {
    ++line_no;
    const auto nl = content.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const std::string line = content.substr(pos, complete ? nl - pos : std::string::npos);
    CaseResult r;
    const bool ok = complete && parse_row(line, n, r);
    if (!ok) {
      const bool last = !complete || nl + 1 == content.size();
      if (!last)
        throw InputError(path, "line " + std::to_string(line_no),
                         "unreadable row before the end of the file");
      out.torn_tail = true;
      break;
    }
    const auto [it, fresh] = seen.emplace(r.id, out.rows.size());
    if (fresh) {
      out.rows.push_back(std::move(r));
    } else if (format_case_row(out.rows[it->second], n) == format_case_row(r, n)) {
      ++out.duplicate_rows;
    } else {
      throw InputError(
          path, "line " + std::to_string(line_no),
          "case " + std::to_string(r.id) + " appears twice with different results (two writers?)");
    }
    pos = nl + 1;
    out.valid_bytes = pos;
  }
  return out;
}

void require_identity(const CasesFile& file, const RowSetIdentity& expected,
                      const std::string& path, const std::string& key) {
  if (!file.identity)
    throw InputError(path, key,
                     "its rows carry no identity (\"# esv rows:\" line): they may come from "
                     "another campaign; use --force or another folder");
  if (!(*file.identity == expected))
    throw InputError(path, key,
                     "its rows were made by " + describe(*file.identity) + ", not by " +
                         describe(expected) + "; use --force or another folder");
}

CasesCsvWriter CasesCsvWriter::open_new(const std::string& path, int n,
                                        const std::optional<RowSetIdentity>& identity) {
  const std::string head =
      (identity ? identity_line(*identity) + '\n' : std::string()) + cases_csv_header(n) + '\n';
  return CasesCsvWriter(RowFileWriter::open_new(path, head, "output.dir"), n);
}

CasesCsvWriter CasesCsvWriter::open_resume(const std::string& path, int n,
                                           std::uintmax_t valid_bytes,
                                           const std::optional<RowSetIdentity>& identity) {
  if (valid_bytes == 0) return open_new(path, n, identity);
  return CasesCsvWriter(RowFileWriter::open_resume(path, valid_bytes, "output.dir"), n);
}

void CasesCsvWriter::write(const CaseResult& r) { file_.append(format_case_row(r, n_)); }

}  // namespace esv
