#include "results/results_folder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/input_error.h"

namespace esv {

namespace {

namespace fs = std::filesystem;

struct Marker {
  const char* file;
  ResultsKind kind;
};

// The files only one command writes; summary.json and map.json stay when their rows are gone.
constexpr Marker kMarkers[] = {
    {"cases.csv", ResultsKind::Run},
    {"summary.json", ResultsKind::Run},
    {"rank-0", ResultsKind::Run},
    {"map.csv", ResultsKind::Map},
    {"map.json", ResultsKind::Map},
    {"falsify.json", ResultsKind::Falsify},
    {"outside.json", ResultsKind::Outside},
    {"trajectory.csv", ResultsKind::Simulate},
    {"trajectory.json", ResultsKind::Simulate},
};

std::optional<std::string> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A file created and removed again: the lock file may exist from before, so only a new file
// proves that the folder takes the results.
void require_writable(const fs::path& dir, const std::string& key) {
  const fs::path probe = dir / ".esv-write-probe";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0 || ::write(fd, "x", 1) != 1) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw InputError(dir.string(), key,
                     std::string("cannot write in the results folder: ") + std::strerror(err));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

const char* command_of(ResultsKind k) {
  switch (k) {
    case ResultsKind::Run:
      return "esv run";
    case ResultsKind::Map:
      return "esv map";
    case ResultsKind::Falsify:
      return "esv falsify";
    case ResultsKind::Outside:
      return "esv falsify --outside";
    case ResultsKind::Simulate:
      return "esv simulate";
  }
  return "esv";
}

std::optional<FolderResults> results_in(const std::string& dir) {
  std::error_code ec;
  for (const Marker& m : kMarkers)
    if (fs::exists(fs::path(dir) / m.file, ec))
      return FolderResults{m.kind, (fs::path(dir) / m.file).string()};
  return std::nullopt;
}

void claim_results_folder(const FolderClaim& c) {
  const fs::path dir(c.dir);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(c.dir, c.key, "is a file, not a results folder");
  if (!c.force) {
    if (const auto found = results_in(c.dir)) {
      if (found->kind != c.mine)
        throw InputError(found->marker, c.key,
                         std::string("holds the results of ") + command_of(found->kind) +
                             "; choose another folder or pass --force to replace them");
      const auto copy = read_file(dir / "campaign.toml");
      if (copy && *copy != c.campaign_text)
        throw InputError(found->marker, c.key,
                         std::string("holds the results of another campaign (") +
                             (dir / "campaign.toml").string() +
                             " differs); choose another folder or pass --force to replace them");
      if (c.own_kind_needs_force)
        throw InputError(found->marker, c.key,
                         "results already exist; pass --force to replace them");
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(c.dir, c.key, "cannot create the results folder: " + ec.message());
  require_writable(dir, c.key);
  // --force replaces: the files that told another command's results apart go, so the folder
  // holds one command's results only (folders such as counterexamples/ stay).
  if (c.force)
    for (const Marker& m : kMarkers)
      if (m.kind != c.mine && fs::is_regular_file(dir / m.file, ec)) fs::remove(dir / m.file, ec);
}

}  // namespace esv
