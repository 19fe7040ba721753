// `esv bounds FILE... [--epsilon E] [--variant proof|printed] [--trace] [--json]`: the guarantee of
// each campaign file, as a table in the paper's layout or as JSON.
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "bounds/guarantee.h"
#include "bounds/guarantee_json.h"
#include "cli/commands.h"
#include "io/campaign_file.h"

namespace esv::cli {

namespace {

struct BoundsOptions {
  std::vector<std::string> files;
  std::optional<double> epsilon;
  std::string variant;
  bool trace = false;
  bool json = false;
};

std::string list(const Eigen::VectorXd& v, const char* spec = "{:.4g}") {
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    s += (i ? "/" : "") + fmt::format(fmt::runtime(spec), v(i));
  return s;
}

// Channel i is row i of U (docs/theory.md §1): its h̄_i, U's row, and the θ-coordinate it acts on.
void print_channels(const Guarantee& g) {
  std::string rows, pairs;
  for (Eigen::Index i = 0; i < g.U.rows(); ++i) {
    std::string row;
    for (Eigen::Index j = 0; j < g.U.cols(); ++j)
      row += fmt::format("{}{:.4f}", j ? ", " : "", g.U(i, j));
    rows += fmt::format("{}[{}]", i ? ", " : "", row);
    pairs += fmt::format("{}{}<->theta_{}", i ? ", " : "", i + 1,
                         i < static_cast<Eigen::Index>(g.pairing.size()) ? g.pairing[i] + 1 : 0);
  }
  fmt::print("  channels ({}): h_bar = {}; U = [{}]; channel<->coordinate {}\n", g.channel_rule,
             list(g.h_bar), rows, pairs);
}

void print_table(const std::vector<std::pair<std::string, Guarantee>>& rows, bool trace) {
  fmt::print("{:<28} {:<10} {:<7} {:<15} {:<6} {:<10} {:<9} {:<8} {:<21} {:<21}\n", "file",
             "theorem", "variant", "delta", "kappa", "epsilon*", "omega*", "epsilon",
             "B_bar (vartheta)", "B (theta)");
  for (const auto& [file, g] : rows) {
    const std::string eps_star = g.eps_star ? fmt::format("{:.4g}", *g.eps_star) : "-";
    const std::string omega =
        g.eps_star ? fmt::format("{:.2f}", 2 * std::numbers::pi / *g.eps_star) : "-";
    const std::string eps = g.epsilon > 0 ? fmt::format("{:.4g}", g.epsilon) : "-";
    const std::string B = g.refined_B ? list(*g.refined_B) : "-";
    const std::string Bt = g.refined_B_theta ? list(*g.refined_B_theta) : "-";
    const double kappa =
        is_one_dimensional(g.theorem) ? 0.5 * (g.inputs.h_M - g.inputs.h_m) : g.inputs.kappa;
    fmt::print("{:<28} {:<10} {:<7} {:<15} {:<6.3g} {:<10} {:<9} {:<8} {:<21} {:<21}\n",
               std::filesystem::path(file).stem().string(), to_string(g.theorem),
               to_string(g.variant), list(g.delta), kappa, eps_star, omega, eps, B, Bt);
    if (!g.feasible) fmt::print("  {}\n", g.reason);
    print_channels(g);
    for (const auto& w : g.warnings) fmt::print("  warning: {}\n", w);
    if (trace && !g.trace.empty()) {
      fmt::print("  Remark 3 at epsilon = {:.6g} ({}):\n", g.epsilon, g.refinement_stop);
      for (std::size_t r = 0; r < g.trace.size(); ++r)
        fmt::print(
            "    round {:>3}: sigma0 = {:<24} sigma = {:<24} B = {} ({} fixed-point steps)\n",
            r + 1, list(g.trace[r].sigma0, "{:.6g}"), list(g.trace[r].sigma, "{:.6g}"),
            list(g.trace[r].bound, "{:.6g}"), g.trace[r].fixed_point_iterations);
    }
  }
}

}  // namespace

void add_bounds_command(CLI::App& app, int& exit_status) {
  auto opt = std::make_shared<BoundsOptions>();
  auto* cmd = app.add_subcommand("bounds",
                                 "Guarantees of Theorems 1/2, Corollaries 2/3 for campaign files");
  cmd->add_option("files", opt->files, "campaign files (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--epsilon", opt->epsilon,
                  "dither period epsilon to evaluate at (overrides the file)");
  cmd->add_option("--variant", opt->variant, "formula variant (overrides the file)")
      ->check(CLI::IsMember({"proof", "printed"}));
  cmd->add_flag("--trace", opt->trace, "print the Remark 3 iteration trace");
  cmd->add_flag("--json", opt->json, "machine-readable output");
  cmd->callback([opt, &exit_status] {
    std::optional<FormulaVariant> variant;
    if (!opt->variant.empty())
      variant = opt->variant == "proof" ? FormulaVariant::Proof : FormulaVariant::Printed;
    std::vector<std::pair<std::string, Guarantee>> rows;
    for (const auto& f : opt->files)
      rows.emplace_back(f, compute_guarantee(load_campaign(f), opt->epsilon, variant));
    for (const auto& [file, g] : rows)
      if (!g.pairing_warning.empty())
        fmt::print(stderr, "{}: warning: {}\n", file, g.pairing_warning);
    if (opt->json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& [file, g] : rows) {
        nlohmann::json j = to_json(g, opt->trace);
        j["file"] = file;
        out.push_back(j);
      }
      std::cout << out.dump(2) << "\n";
    } else {
      print_table(rows, opt->trace);
    }
    exit_status = 0;
  });
}

}  // namespace esv::cli
