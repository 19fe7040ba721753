#include "regress/baseline.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "results/json_number.h"

namespace esv::regress {

namespace {

using nlohmann::json;

json number(double v) { return json_number(v); }

json vector_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v(i)));
  return a;
}

// {"p0": v, "p5": v, ...} from summary's [{"p": 0.05, "value": v, "ci": [..]}, ...].
json quantile_values(const json& block) {
  json out = json::object();
  for (const auto& q : block.at("quantiles"))
    out[fmt::format("p{:g}", 100.0 * q.at("p").get<double>())] = q.at("value");
  return out;
}

// Leaves of a JSON value, in document order, with paths "a.b[1]" (array indices 1-based, like the
// coordinates of the reports).
void flatten(const json& v, const std::string& path,
             std::vector<std::pair<std::string, json>>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it)
      flatten(it.value(), path.empty() ? it.key() : path + "." + it.key(), out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i)
      flatten(v[i], fmt::format("{}[{}]", path, i + 1), out);
  } else {
    out.emplace_back(path, v);
  }
}

std::string show(const json& v) {
  if (v.is_number_float()) return fmt::format("{:.12g}", v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

double tolerance_for(const std::string& path, const Tolerances& t) {
  if (path.rfind("analytic.", 0) == 0) return t.analytic_rel;
  if (path.rfind("statistics.", 0) == 0) return t.statistic_rel;
  return 0.0;  // counts, names: exact
}

Difference compare_value(const std::string& path, const json* base, const json* cur, double tol) {
  Difference d;
  d.figure = path;
  d.baseline = base ? show(*base) : "-";
  d.current = cur ? show(*cur) : "-";
  d.tolerance = tol;
  d.relative = NAN;
  if (!base || !cur) {
    d.verdict = Verdict::Fail;
    d.why = base ? "missing in this run" : "not in the baseline";
    return d;
  }
  if (base->is_number() && cur->is_number()) {
    const double b = base->get<double>(), c = cur->get<double>();
    if (b == c) return d;  // Same
    const double scale = std::max(std::abs(b), std::abs(c));
    d.relative = std::abs(c - b) / scale;
    d.verdict = d.relative <= tol ? Verdict::Within : Verdict::Fail;
    if (d.verdict == Verdict::Fail) d.why = tol > 0 ? "beyond tolerance" : "changed";
    return d;
  }
  if (*base == *cur) return d;
  d.verdict = Verdict::Fail;
  d.why = "changed";
  return d;
}

std::int64_t count_of(const json& current, const char* key) {
  const auto& c = current.at("counts");
  return c.contains(key) ? c.at(key).get<std::int64_t>() : 0;
}

}  // namespace

Difference failure(std::string figure, std::string current, std::string why) {
  return Difference{std::move(figure), std::string(1, '-'), std::move(current), NAN, 0.0,
                    Verdict::Fail,     std::move(why)};
}

json make_baseline(const std::string& campaign, const Guarantee& g, const json& statistics) {
  json b;
  b["campaign"] = campaign;
  json a;
  a["epsilon"] = g.epsilon;
  a["epsilon_star"] = g.eps_star ? json(*g.eps_star) : json(nullptr);
  a["D_M"] = g.D_M;
  a["delta"] = vector_json(g.delta);
  a["Omega"] = vector_json(g.Omega);
  a["Omega_theta"] = vector_json(g.Omega_theta);
  a["refined_UB"] = g.refined_B ? vector_json(*g.refined_B) : json(nullptr);
  a["refined_UB_theta"] = g.refined_B_theta ? vector_json(*g.refined_B_theta) : json(nullptr);
  a["T"] = vector_json(g.finite_time_T);
  b["analytic"] = a;
  json counts = statistics.at("counts");
  counts["cases"] = statistics.at("cases");
  b["counts"] = counts;
  json s;
  const json worst = quantile_values(statistics.at("worst_ratio"));
  s["worst_ratio"] = {{"p50", worst.value("p50", json(nullptr))},
                      {"p100", worst.value("p100", json(nullptr))}};
  json coords = json::array();
  for (const auto& c : statistics.at("coordinates"))
    coords.push_back({{"conservatism", quantile_values(c.at("conservatism"))},
                      {"conservatism_refined", quantile_values(c.at("conservatism_refined"))}});
  s["coordinates"] = coords;
  b["statistics"] = s;
  return b;
}

std::vector<Difference> run_failures(const json& current) {
  std::vector<Difference> out;
  for (const char* key : {"violation", "diverged"}) {
    const auto k = count_of(current, key);
    if (k == 0) continue;
    out.push_back(
        failure(std::string("counts.") + key, std::to_string(k),
                fmt::format("{} case(s) {} the guarantee", k,
                            std::string(key) == "violation" ? "violate" : "diverged under")));
  }
  return out;
}

std::vector<Difference> compare_baseline(const json& baseline, const json& current,
                                         const Tolerances& tolerances) {
  std::vector<Difference> out = run_failures(current);
  std::vector<std::pair<std::string, json>> b, c;
  flatten(baseline, "", b);
  flatten(current, "", c);
  auto find = [](const std::vector<std::pair<std::string, json>>& v, const std::string& key) {
    const auto it =
        std::find_if(v.begin(), v.end(), [&key](const auto& e) { return e.first == key; });
    return it == v.end() ? nullptr : &it->second;
  };
  for (const auto& [path, value] : b) {
    Difference d = compare_value(path, &value, find(c, path), tolerance_for(path, tolerances));
    if (d.verdict != Verdict::Same) out.push_back(std::move(d));
  }
  for (const auto& [path, value] : c)
    if (!find(b, path)) out.push_back(compare_value(path, nullptr, &value, 0.0));
  return out;
}

bool any_failure(const std::vector<Difference>& diffs) {
  return std::any_of(diffs.begin(), diffs.end(),
                     [](const Difference& d) { return d.verdict == Verdict::Fail; });
}

std::string format_differences(const std::string& campaign, const std::vector<Difference>& diffs) {
  if (diffs.empty()) return {};
  std::size_t wc = campaign.size(), wf = 6, wb = 8, wn = 7;
  for (const auto& d : diffs) {
    wf = std::max(wf, d.figure.size());
    wb = std::max(wb, d.baseline.size());
    wn = std::max(wn, d.current.size());
  }
  std::string s =
      fmt::format("{:<{}}  {:<{}}  {:>{}}  {:>{}}  {:>11}  {:>9}  {}\n", "campaign", wc, "figure",
                  wf, "baseline", wb, "current", wn, "rel. change", "tolerance", "verdict");
  for (const auto& d : diffs) {
    const std::string rel = std::isnan(d.relative) ? "-" : fmt::format("{:.3g}", d.relative);
    const std::string tol = d.tolerance > 0 ? fmt::format("{:.3g}", d.tolerance) : "exact";
    const std::string verdict = d.verdict == Verdict::Fail     ? "FAIL (" + d.why + ")"
                                : d.verdict == Verdict::Within ? "ok (within tolerance)"
                                                               : "same";
    s += fmt::format("{:<{}}  {:<{}}  {:>{}}  {:>{}}  {:>11}  {:>9}  {}\n", campaign, wc, d.figure,
                     wf, d.baseline, wb, d.current, wn, rel, tol, verdict);
  }
  return s;
}

}  // namespace esv::regress
