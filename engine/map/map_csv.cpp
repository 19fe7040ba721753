#include "map/map_csv.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/input_error.h"
#include "results/atomic_file.h"

namespace esv::map {

namespace {

constexpr const char* kMagic = "# esv map v2 ";  // v2: the step-halving columns

std::string opt(const std::optional<double>& v) { return csv_number(v.value_or(NAN)); }
std::string text(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = c == ',' ? ';' : '\'';
  return s;
}
double at(const std::vector<double>& v, int i) {
  return i < static_cast<int>(v.size()) ? v[static_cast<std::size_t>(i)] : NAN;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (;;) {
    const auto c = line.find(',', from);
    out.push_back(line.substr(from, c == std::string::npos ? std::string::npos : c - from));
    if (c == std::string::npos) return out;
    from = c + 1;
  }
}

}  // namespace

std::vector<std::string> map_columns(int n) {
  std::vector<std::string> c{"point",
                             "ix",
                             "iy",
                             "x",
                             "y",
                             "epsilon",
                             "eps_cert",
                             "a5_ok",
                             "assumptions_ok",
                             "feasible",
                             "certified",
                             "eps_star",
                             "eps_star_admissible",
                             "D_M",
                             "phi1_max",
                             "delay_product"};
  for (const char* f : {"delta", "Omega", "refined_ub", "T"})
    for (int i = 1; i <= n; ++i) c.push_back(fmt::format("{}_{}", f, i));
  for (const char* f : {"cases",
                        "outside_assumptions",
                        "outside_sigma0",
                        "converged",
                        "diverged",
                        "left_box",
                        "undecided",
                        "box_exits",
                        "convergent",
                        "tail_max",
                        "tail_ratio_max",
                        "peak_max",
                        "conservatism",
                        "halving_case",
                        "tail_max_dt2",
                        "halving_error",
                        "halving_outcome_same",
                        "search_simulations",
                        "search_tail_ratio",
                        "search_asymptotic_ratio",
                        "search_violation",
                        "search_note",
                        "reason",
                        "sim_reason"})
    c.emplace_back(f);
  return c;
}

std::string format_row(const MapRow& r, int n) {
  const PointAnalysis& a = r.a;
  std::vector<std::string> f{std::to_string(r.point),
                             std::to_string(r.ix),
                             std::to_string(r.iy),
                             csv_number(r.x),
                             csv_number(r.y),
                             csv_number(a.epsilon),
                             csv_number(a.eps_cert),
                             std::to_string(a.a5_ok),
                             std::to_string(a.assumptions_ok),
                             std::to_string(a.feasible),
                             std::to_string(a.certified),
                             opt(a.eps_star),
                             opt(a.eps_star_admissible),
                             csv_number(a.D_M),
                             csv_number(a.phi1_max),
                             csv_number(a.delay_product)};
  for (const auto* v : {&a.delta, &a.omega, &a.refined, &a.finite_time})
    for (int i = 0; i < n; ++i) f.push_back(csv_number(at(*v, i)));
  for (const std::int64_t k : {r.cases, r.outside_assumptions, r.outside_sigma0, r.converged,
                               r.diverged, r.left_box, r.undecided, r.box_exits})
    f.push_back(std::to_string(k));
  f.push_back(std::to_string(r.convergent()));
  for (const double v : {r.tail_max, r.tail_ratio_max, r.peak_max, r.conservatism})
    f.push_back(csv_number(v));
  f.push_back(r.halving_case >= 0 ? std::to_string(r.halving_case) : "");
  f.push_back(csv_number(r.tail_dt2));
  f.push_back(csv_number(r.halving_error));
  f.push_back(r.halving_same >= 0 ? std::to_string(r.halving_same) : "");
  f.push_back(std::to_string(r.search_simulations));
  f.push_back(csv_number(r.search_tail));
  f.push_back(csv_number(r.search_asymptotic));
  f.push_back(r.search_violation >= 0 ? std::to_string(r.search_violation) : "");
  f.push_back(text(r.search_note));
  f.push_back(text(a.reason));
  f.push_back(text(a.sim_reason));
  std::string line;
  for (std::size_t i = 0; i < f.size(); ++i) line += (i ? "," : "") + f[i];
  return line;
}

double CsvRow::number(const std::string& column) const {
  const auto it = field.find(column);
  if (it == field.end() || it->second.empty()) return NAN;
  return std::strtod(it->second.c_str(), nullptr);
}

MapCsvFile read_map_csv(const std::string& path, int n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot be read");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string all = buf.str();
  MapCsvFile file;
  const std::vector<std::string> columns = map_columns(n);
  std::string header;
  for (std::size_t k = 0; k < columns.size(); ++k) header += (k ? "," : "") + columns[k];
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < all.size()) {
    const auto nl = all.find('\n', pos);
    if (nl == std::string::npos) break;  // torn last line: not a row
    const std::string line = all.substr(pos, nl - pos);
    ++line_no;
    if (line_no == 1) {
      if (line.rfind(kMagic, 0) != 0) throw InputError(path, "", "not a map.csv of esv map v2");
      file.identity = line.substr(std::string(kMagic).size());
    } else if (line_no == 2) {
      if (line != header)
        throw InputError(path, "", fmt::format("columns differ from a {}-channel map", n));
    } else {
      const auto fields = split_fields(line);
      if (fields.size() != columns.size()) break;  // torn: ignore the rest
      CsvRow row;
      row.line = line;
      for (std::size_t k = 0; k < columns.size(); ++k) row.field[columns[k]] = fields[k];
      row.point = std::strtoll(fields[0].c_str(), nullptr, 10);
      file.rows.push_back(std::move(row));
    }
    pos = nl + 1;
    file.valid_bytes = pos;
  }
  if (line_no < 2) throw InputError(path, "", "has no header (not a map.csv)");
  return file;
}

MapCsvWriter MapCsvWriter::open_new(const std::string& path, const std::string& identity, int n) {
  const auto columns = map_columns(n);
  std::string head = kMagic + identity + '\n';
  for (std::size_t k = 0; k < columns.size(); ++k) head += (k ? "," : "") + columns[k];
  return MapCsvWriter(RowFileWriter::open_new(path, head + '\n', "--out"));
}

MapCsvWriter MapCsvWriter::open_resume(const std::string& path, std::uintmax_t valid_bytes) {
  return MapCsvWriter(RowFileWriter::open_resume(path, valid_bytes, "--resume"));
}

void MapCsvWriter::write_line(const std::string& line) { file_.append(line + '\n'); }

void finish_map_csv(const std::string& path, const MapCsvFile& file, int n) {
  std::vector<const CsvRow*> rows;
  for (const auto& r : file.rows) rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const CsvRow* a, const CsvRow* b) { return a->point < b->point; });
  replace_file_atomically(
      path,
      [&](const std::string& tmp) {
        MapCsvWriter w = MapCsvWriter::open_new(tmp, file.identity, n);
        std::int64_t last = -1;
        for (const CsvRow* r : rows) {
          if (r->point == last) continue;  // a row written twice (resume after a torn flush)
          w.write_line(r->line);
          last = r->point;
        }
      },
      "--out");
}

}  // namespace esv::map
