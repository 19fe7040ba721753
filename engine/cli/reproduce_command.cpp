// `esv reproduce [--out DIR] [--campaigns DIR]`: writes DIR/REPRODUCTION.md, the comparison of
// every number of the paper's Tables 1-6 and (eq16) with what the bounds engine computes from the
// campaign files in campaigns/paper/.
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "bounds/reproduction.h"
#include "cli/commands.h"
#include "cli/path_option.h"
#include "core/input_error.h"
#include "esv_source_dir.h"
#include "io/campaign_file.h"

namespace esv::cli {

namespace {
struct ReproduceOptions {
  std::string out = "results/paper";
  std::string campaigns;
};
}  // namespace

void add_reproduce_command(CLI::App& app, int& exit_status) {
  auto opt = std::make_shared<ReproduceOptions>();
  auto* cmd = app.add_subcommand(
      "reproduce", "Reproduce the paper's Tables 1-6 and (eq16) into REPRODUCTION.md");
  cmd->add_option("--out", opt->out, "output folder (default results/paper)")
      ->check(results_path_check());
  cmd->add_option(
      "--campaigns", opt->campaigns,
      "folder of the paper's campaign files (default campaigns/paper, else the source tree's)");
  cmd->callback([opt, &exit_status] {
    namespace fs = std::filesystem;
    std::string dir = opt->campaigns;
    if (dir.empty())
      dir = fs::is_directory("campaigns/paper") ? "campaigns/paper"
                                                : std::string(ESV_SOURCE_DIR "/campaigns/paper");
    if (!fs::is_directory(dir)) throw InputError("", "--campaigns", "no such folder: " + dir);
    const auto rows = reproduce_paper([&](const std::string& name) {
      return load_campaign((fs::path(dir) / (name + ".toml")).string());
    });
    std::error_code ec;
    fs::create_directories(opt->out, ec);
    if (ec) throw InputError(opt->out, "--out", "cannot create the folder: " + ec.message());
    const fs::path path = fs::path(opt->out) / "REPRODUCTION.md";
    std::ofstream f(path);
    if (!f) throw InputError("", "--out", "cannot write " + path.string());
    f << reproduction_markdown(rows, "campaigns/paper/*.toml");
    int matches = 0, differs = 0;
    for (const auto& r : rows) {
      matches += r.status == ReproductionStatus::Matches;
      differs += r.status == ReproductionStatus::Differs;
    }
    fmt::print("wrote {}: {} printed numbers match, {} differ (causes in the file)\n",
               path.string(), matches, differs);
    exit_status = 0;
  });
}

}  // namespace esv::cli
