#include "bounds/reproduction.h"

#include <fmt/core.h>

#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include "bounds/guarantee.h"
#include "bounds/refined_bound.h"

namespace esv {

const char* to_string(ReproductionStatus s) {
  switch (s) {
    case ReproductionStatus::Matches:
      return "matches";
    case ReproductionStatus::Differs:
      return "differs";
    case ReproductionStatus::Input:
      return "input";
    case ReproductionStatus::OtherWork:
      return "other work";
  }
  return "?";
}

double printed_quantum(const std::string& printed) {
  const auto e = printed.find_first_of("eE");
  const std::string mantissa = printed.substr(0, e);
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  const int exponent = e == std::string::npos ? 0 : std::stoi(printed.substr(e + 1));
  return std::pow(10.0, exponent - decimals);
}

bool rounds_to(double x, const std::string& printed) {
  const double q = printed_quantum(printed), p = std::stod(printed);
  return std::abs(std::round(x / q) * q - p) < 1e-6 * q;
}

bool truncates_to(double x, const std::string& printed) {
  const double q = printed_quantum(printed), p = std::stod(printed);
  return std::abs(std::trunc(x / q) * q - p) < 1e-6 * q;
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string num(double x) { return fmt::format("{:.6g}", x); }

const PrintedValue* find_ref(const std::string& example, Quantity q, int index) {
  for (const auto& r : paper_reference())
    if (r.example == example && r.quantity == q && r.index == index) return &r;
  return nullptr;
}

struct Computed {
  std::optional<double> value;
  std::string text;
};

// What the paper's row computes for `ref`, from guarantee `g`.
Computed compute_value(const PrintedValue& ref, const Guarantee& g) {
  auto some = [](double x) { return Computed{x, num(x)}; };
  const int i = ref.index;
  switch (ref.quantity) {
    case Quantity::Delta:
      return some(g.delta(i));
    case Quantity::EpsilonStar:
      return g.eps_star ? some(*g.eps_star) : Computed{std::nullopt, "none (infeasible)"};
    case Quantity::OmegaStar:
      return g.eps_star ? some(kTwoPi / *g.eps_star) : Computed{std::nullopt, "none (infeasible)"};
    case Quantity::RefinedBound:
      return g.refined_B ? some((*g.refined_B)(i)) : Computed{std::nullopt, "no bound"};
    case Quantity::BoundNorm:
      return g.refined_B ? some(g.refined_B->norm()) : Computed{std::nullopt, "no bound"};
    case Quantity::ThetaBound:
      return g.refined_B_theta ? some((*g.refined_B_theta)(i)) : Computed{std::nullopt, "no bound"};
    case Quantity::ThetaSigma0: {
      const Eigen::VectorXd s0 = g.U.cwiseAbs().fullPivLu().solve(g.sigma0);  // |U| σ0 = σ̄0
      return some(s0(i));
    }
    default:
      return {};
  }
}

double input_value(const PrintedValue& ref, const CampaignSpec& s) {
  if (ref.label == "sigma0") return s.guarantee.sigma0(0);
  if (ref.label == "sigma") return s.guarantee.sigma(0);
  if (ref.label == "mu") return s.plant.mu;
  if (ref.label == "D") return s.plant.input_delays(0);
  if (ref.label == "kappa")
    return is_one_dimensional(s.guarantee.theorem) ? 0.5 * (s.plant.h_M - s.plant.h_m)
                                                   : s.plant.kappa;
  return std::nan("");
}

// Hypotheses for the refined-bound entries of one row, each evaluated by the engine. A hypothesis
// explains the row only if it reproduces every B̄ entry of that row at the printed precision.
std::string bound_cause(const PrintedValue& ref, const Guarantee& g, const CampaignSpec& spec) {
  std::vector<const PrintedValue*> refs;
  for (const auto& r : paper_reference())
    if (r.example == ref.example && r.quantity == ref.quantity) refs.push_back(&r);
  auto explains = [&](const Eigen::VectorXd& B) {
    for (const PrintedValue* r : refs) {
      const double x = r->quantity == Quantity::BoundNorm ? B.norm() : B(r->index);
      if (!rounds_to(x, r->printed)) return false;
    }
    return true;
  };
  auto pick = [&](const Eigen::VectorXd& B) {
    return num(ref.quantity == Quantity::BoundNorm ? B.norm() : B(ref.index));
  };
  std::vector<std::string> found;
  const double beta = spec.guarantee.beta, gamma = spec.guarantee.gamma;
  for (std::size_t j = 0; j + 1 < g.trace.size(); ++j)
    if (explains(g.trace[j].bound))
      found.push_back(
          fmt::format("round {} of the {} rounds of Remark 3 at epsilon = {} gives {} "
                      "(the paper stopped the refinement earlier)",
                      j + 1, g.trace.size(), num(g.epsilon), pick(g.trace[j].bound)));
  if (g.eps_star && *g.eps_star != g.epsilon) {
    const RefinedBound r = refine_bound(g.inputs, *g.eps_star, g.sigma0, beta, gamma);
    if (r.B && explains(*r.B))
      found.push_back(
          fmt::format("the UB at the unrounded epsilon* = {} gives {} (the row's "
                      "epsilon is {})",
                      num(*g.eps_star), pick(*r.B), num(g.epsilon)));
    for (std::size_t j = 0; j + 1 < r.trace.size(); ++j)
      if (explains(r.trace[j].bound))
        found.push_back(fmt::format("round {} of Remark 3 at the unrounded epsilon* = {} gives {}",
                                    j + 1, num(*g.eps_star), pick(r.trace[j].bound)));
  }
  if (g.variant == FormulaVariant::Printed && g.inputs.kappa != 0.0) {
    FormulaInputs proof = g.inputs;
    proof.variant = FormulaVariant::Proof;
    const RefinedBound r = refine_bound(proof, g.epsilon, g.sigma0, beta, gamma);
    if (r.B && explains(*r.B))
      found.push_back(
          fmt::format("the proof variant (X = ||a|| in Delta-tilde-2) gives {}", pick(*r.B)));
  }
  if (found.empty()) return "";
  std::string s = "consistent with: ";
  for (std::size_t j = 0; j < found.size(); ++j) s += (j ? "; or " : "") + found[j];
  return s;
}

std::string not_established(double x, double p, bool is_bound) {
  const double rel = (x - p) / p * 100.0;
  std::string s = fmt::format(
      "not established (checked: rounding vs truncation, a factor 10{}); computed is {:.1f}% {} "
      "than printed",
      is_bound ? ", UB at the unrounded epsilon*, the proof variant, earlier Remark 3 rounds" : "",
      std::abs(rel), rel < 0 ? "smaller" : "larger");
  if (is_bound)
    s += rel < 0 ? ": the printed bound is looser than what the formulas give (still valid)"
                 : ": the printed bound is tighter than what the formulas support";
  return s;
}

ReproductionRow reproduce_one(const PrintedValue& ref, const CampaignSpec& spec,
                              const Guarantee& g) {
  ReproductionRow row{ref, "", ReproductionStatus::Differs, ""};
  if (ref.quantity == Quantity::Input) {
    const double v = input_value(ref, spec);
    row.status = ReproductionStatus::Input;
    row.computed = num(v);
    row.cause = rounds_to(v, ref.printed) ? "the campaign states the printed value"
                                          : "the campaign states a different value";
    return row;
  }
  if (ref.quantity == Quantity::NoGuarantee) {
    row.computed = g.eps_star ? fmt::format("epsilon* = {}", num(*g.eps_star)) : "no guarantee";
    row.status = g.eps_star ? ReproductionStatus::Differs : ReproductionStatus::Matches;
    if (!g.eps_star) row.cause = g.reason;
    return row;
  }
  const Computed c = compute_value(ref, g);
  row.computed = c.text;
  if (!c.value) {
    row.cause = "the engine gives no value: " + g.reason;
    return row;
  }
  const double x = *c.value, p = std::stod(ref.printed);
  if (rounds_to(x, ref.printed)) {
    row.status = ReproductionStatus::Matches;
    return row;
  }
  if (truncates_to(x, ref.printed)) {
    row.cause = fmt::format(
        "truncated, not rounded: {} rounds to {} but truncates to the printed {}", num(x),
        num(std::round(x / printed_quantum(ref.printed)) * printed_quantum(ref.printed)),
        ref.printed);
    return row;
  }
  if (rounds_to(x * 10.0, ref.printed) || rounds_to(x / 10.0, ref.printed)) {
    row.cause = fmt::format("decimal slip: the printed {} is {} the computed {}", ref.printed,
                            rounds_to(x * 10.0, ref.printed) ? "10 times" : "a tenth of", num(x));
    return row;
  }
  if (ref.quantity == Quantity::OmegaStar) {
    if (const PrintedValue* pe = find_ref(ref.example, Quantity::EpsilonStar, 0)) {
      // The tables compute ω* from ε* rounded to its printed digits.
      const double q = printed_quantum(pe->printed);
      const double w_rounded = kTwoPi / (std::round(*g.eps_star / q) * q);
      if (rounds_to(*g.eps_star, pe->printed) && rounds_to(w_rounded, ref.printed)) {
        // Show the value that was compared; the unrounded 2π/ε* goes into the note.
        row.status = ReproductionStatus::Matches;
        row.cause = fmt::format(
            "as the paper does, omega* = 2 pi / epsilon* with epsilon* rounded to "
            "its printed digits ({}); 2 pi / unrounded epsilon* = {}",
            pe->printed, row.computed);
        row.computed = num(w_rounded);
        return row;
      }
      const double w = kTwoPi / std::stod(pe->printed);
      if (rounds_to(w, ref.printed) || truncates_to(w, ref.printed))
        return row.cause = fmt::format(
                   "printed omega* = 2 pi / (printed epsilon* {}) = {}{}: "
                   "follows the printed epsilon*, whose difference it inherits",
                   pe->printed, num(w), rounds_to(w, ref.printed) ? "" : " (truncated)"),
               row;
    }
  }
  if (ref.quantity == Quantity::RefinedBound || ref.quantity == Quantity::BoundNorm) {
    row.cause = bound_cause(ref, g, spec);
    if (row.cause.empty()) row.cause = not_established(x, p, true);
    return row;
  }
  if (ref.quantity == Quantity::ThetaBound) {
    // Is the printed arithmetic right, from the printed B̄ of the same example?
    Eigen::VectorXd Bp(g.n);
    bool all = true;
    for (int j = 0; j < g.n; ++j) {
      const PrintedValue* b = find_ref(ref.example, Quantity::RefinedBound, j);
      if (!b) {
        all = false;
        break;
      }
      Bp(j) = std::stod(b->printed);
    }
    if (all) {
      const double from_printed = (g.U.cwiseAbs().transpose() * Bp)(ref.index);
      if (rounds_to(from_printed, ref.printed))
        return row.cause = fmt::format(
                   "the printed arithmetic is right (sum_j |b_ji| * printed "
                   "B_j = {}); the difference is that of the printed B",
                   num(from_printed)),
               row;
    }
  }
  row.cause = not_established(x, p, false);
  return row;
}

}  // namespace

std::vector<ReproductionRow> reproduce_paper(const CampaignLoader& load) {
  std::map<std::string, std::pair<CampaignSpec, Guarantee>> cache;
  std::vector<ReproductionRow> rows;
  for (const PrintedValue& ref : paper_reference()) {
    if (ref.quantity == Quantity::OtherWork) {
      rows.push_back({ref, "-", ReproductionStatus::OtherWork,
                      "quoted from the cited work; its formulas are not part of this paper"});
      continue;
    }
    auto it = cache.find(ref.example);
    if (it == cache.end()) {
      CampaignSpec s = load(ref.example);
      Guarantee g = compute_guarantee(s);
      it = cache.emplace(ref.example, std::make_pair(std::move(s), std::move(g))).first;
    }
    rows.push_back(reproduce_one(ref, it->second.first, it->second.second));
  }
  return rows;
}

std::string reproduction_markdown(const std::vector<ReproductionRow>& rows,
                                  const std::string& source) {
  int matches = 0, differs = 0, inputs = 0, other = 0;
  for (const auto& r : rows) {
    switch (r.status) {
      case ReproductionStatus::Matches:
        ++matches;
        break;
      case ReproductionStatus::Differs:
        ++differs;
        break;
      case ReproductionStatus::Input:
        ++inputs;
        break;
      case ReproductionStatus::OtherWork:
        ++other;
        break;
    }
  }
  std::string md;
  md += "# Reproduction of the paper's Tables 1-6 and (eq16)\n\n";
  md += "Generated by `esv reproduce` (engine/bounds/reproduction.cpp) from " + source +
        "; do not edit by hand. Printed values: engine/bounds/paper_reference.cpp.\n\n";
  md +=
      "Every computed value comes from the formulas of docs/theory.md as implemented in "
      "engine/bounds (the tables use the `printed` variant of the Delta-bar-2 term), at the "
      "epsilon "
      "the row states. *matches*: the computed value rounds to the printed one at the printed "
      "precision. *differs*: it does not; the cause column states what computation established "
      "(each cause is a hypothesis the engine evaluated), or says that no tested hypothesis "
      "explains it. *input*: a parameter of the row, checked against the campaign file. *other "
      "work*: rows quoted from the cited papers.\n\n";
  md += fmt::format(
      "Summary: {} computed numbers match, {} differ; {} inputs; {} entries quote other "
      "work.\n",
      matches, differs, inputs, other);
  std::string table;
  for (const auto& r : rows) {
    if (r.ref.table != table) {
      table = r.ref.table;
      md += "\n## " + table +
            "\n\n| row | quantity | printed | computed | status | cause / note |\n"
            "|---|---|---|---|---|---|\n";
    }
    std::string cause = r.cause;
    if (!r.ref.note.empty())
      cause += (cause.empty() ? "" : ". ") + std::string("Paper: ") + r.ref.note;
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n",
                      r.ref.example.empty() ? "-" : r.ref.example, r.ref.label, r.ref.printed,
                      r.computed, to_string(r.status), cause);
  }
  return md;
}

}  // namespace esv
