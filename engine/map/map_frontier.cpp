#include "map/map_frontier.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace esv::map {

namespace {

using nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Longest run of consecutive `ok` entries (by value order); -1, -1 when none.
std::pair<int, int> longest_run(const std::vector<bool>& ok) {
  int best_a = -1, best_b = -1, best_len = 0, a = -1;
  for (int k = 0; k <= static_cast<int>(ok.size()); ++k) {
    const bool on = k < static_cast<int>(ok.size()) && ok[static_cast<std::size_t>(k)];
    if (on && a < 0) a = k;
    if (!on && a >= 0) {
      if (k - a > best_len) best_a = a, best_b = k - 1, best_len = k - a;
      a = -1;
    }
  }
  return {best_a, best_b};
}

// Edges of the run [a, b] over sorted values v.
json run_json(int a, int b, const std::vector<double>& v) {
  const int last = static_cast<int>(v.size()) - 1;
  if (a < 0) return json{{"exists", false}};
  json lo{{"value", v[a]}, {"censored", a == 0}};
  lo["next"] = a > 0 ? json(v[a - 1]) : json(nullptr);
  json hi{{"value", v[b]}, {"censored", b == last}};
  hi["next"] = b < last ? json(v[b + 1]) : json(nullptr);
  if (b < last) hi["spacing"] = std::abs(v[b + 1] - v[b]);
  if (a > 0) lo["spacing"] = std::abs(v[a] - v[a - 1]);
  return json{{"exists", true}, {"lower", lo}, {"upper", hi}, {"points", b - a + 1}};
}

}  // namespace

double zero_failure_bound(std::int64_t m) {
  return m > 0 ? 1.0 - std::pow(0.05, 1.0 / static_cast<double>(m)) : 1.0;
}

json line_frontier(const std::vector<const CsvRow*>& line, const std::vector<double>& values,
                   const MapAxis& axis, std::int64_t cases) {
  // Value order (an axis may run downwards).
  std::vector<std::size_t> order(line.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> v;
  std::vector<bool> conv, cert;
  std::vector<double> product;
  for (const std::size_t k : order) {
    v.push_back(values[k]);
    conv.push_back(line[k]->number("convergent") == 1);
    cert.push_back(line[k]->number("certified") == 1);
    product.push_back(line[k]->number("delay_product"));
  }
  json j;
  j["key"] = axis.key.path;
  const auto [ea, eb] = longest_run(conv);
  j["empirical"] = run_json(ea, eb, v);
  j["empirical"]["cases_per_point"] = cases;
  j["empirical"]["failure_probability_95"] = zero_failure_bound(cases);
  const auto [ca, cb] = longest_run(cert);
  j["certified_grid"] = run_json(ca, cb, v);
  // ε*: the same at every point of the line unless another key changes it; the least is kept.
  double eps_star = INFINITY, eps_adm = INFINITY;
  bool any_star = false;
  for (const CsvRow* r : line) {
    const double e = r->number("eps_star"), ea2 = r->number("eps_star_admissible");
    if (std::isfinite(e)) eps_star = std::min(eps_star, e), any_star = true;
    if (std::isfinite(ea2)) eps_adm = std::min(eps_adm, ea2);
  }
  j["eps_star"] = any_star ? json(eps_star) : json(nullptr);
  j["eps_star_admissible"] = std::isfinite(eps_adm) ? json(eps_adm) : json(nullptr);
  // Where max_i δ_i D_iM crosses 1/e along the line.
  const double target = std::exp(-1.0);
  double crossing = NAN;
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const double p0 = product[k], p1 = product[k + 1];
    if (std::isfinite(p0) && std::isfinite(p1) && (p0 - target) * (p1 - target) <= 0 && p0 != p1) {
      crossing = v[k] + (target - p0) / (p1 - p0) * (v[k + 1] - v[k]);
      break;
    }
  }
  j["delay_condition"] = number_or_null(crossing);
  if (!std::isfinite(crossing) && !product.empty() && std::isfinite(product.front()))
    j["delay_condition_note"] = product.front() > target ? "delta D_M >= 1/e on the whole line"
                                                         : "delta D_M < 1/e on the whole line";
  if (ea >= 0) {
    const double up = v[static_cast<std::size_t>(eb)];
    if (axis.key.is_epsilon() && any_star) j["ratio_to_eps_star"] = up / eps_star;
    if (std::isfinite(crossing) && crossing != 0) j["ratio_to_delay_condition"] = up / crossing;
  }
  return j;
}

json map_frontiers(const MapCsvFile& file, const MapGrid& grid, std::int64_t cases) {
  std::vector<const CsvRow*> by_point(static_cast<std::size_t>(grid.size()), nullptr);
  for (const auto& r : file.rows)
    if (r.point >= 0 && r.point < grid.size()) by_point[static_cast<std::size_t>(r.point)] = &r;
  json out;
  out["x"] = json::array();
  for (int iy = 0; iy < grid.ny(); ++iy) {
    std::vector<const CsvRow*> line;
    std::vector<double> values;
    for (int ix = 0; ix < grid.nx(); ++ix) {
      const CsvRow* r = by_point[static_cast<std::size_t>(ix + grid.nx() * iy)];
      if (!r) continue;
      line.push_back(r);
      values.push_back(grid.axes[0].values[static_cast<std::size_t>(ix)]);
    }
    json j = line_frontier(line, values, grid.axes[0], cases);
    if (grid.axes.size() > 1) j["at_y"] = grid.axes[1].values[static_cast<std::size_t>(iy)];
    out["x"].push_back(j);
  }
  if (grid.axes.size() > 1) {
    out["y"] = json::array();
    for (int ix = 0; ix < grid.nx(); ++ix) {
      std::vector<const CsvRow*> line;
      std::vector<double> values;
      for (int iy = 0; iy < grid.ny(); ++iy) {
        const CsvRow* r = by_point[static_cast<std::size_t>(ix + grid.nx() * iy)];
        if (!r) continue;
        line.push_back(r);
        values.push_back(grid.axes[1].values[static_cast<std::size_t>(iy)]);
      }
      json j = line_frontier(line, values, grid.axes[1], cases);
      j["at_x"] = grid.axes[0].values[static_cast<std::size_t>(ix)];
      out["y"].push_back(j);
    }
  }
  return out;
}

}  // namespace esv::map
