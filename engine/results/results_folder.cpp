#include "results/results_folder.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/input_error.h"
#include "core/input_file.h"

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
    {"map.csv", ResultsKind::Map},
    {"map.json", ResultsKind::Map},
    {"falsify.json", ResultsKind::Falsify},
    {"evaluations.jsonl", ResultsKind::Falsify},  // a search killed before its falsify.json
    {"outside.json", ResultsKind::Outside},
    {"trajectory.csv", ResultsKind::Simulate},
    {"trajectory.json", ResultsKind::Simulate},
};

// What an MPI rank streams into DIR/rank-<k>/ (dist/result_parts.h, map/map_parts.h): runs and
// maps both write such parts, so the part folder alone does not tell whose results they are.
constexpr Marker kPartMarkers[] = {
    {"cases.csv", ResultsKind::Run},
    {"map.csv", ResultsKind::Map},
};

bool is_rank_part(const fs::directory_entry& e) {
  const std::string name = e.path().filename().string();
  std::error_code ec;
  return name.size() > 5 && name.compare(0, 5, "rank-") == 0 &&
         name.find_first_not_of("0123456789", 5) == std::string::npos && e.is_directory(ec);
}

// DIR/rank-<k>/ folders, sorted by name (none when DIR cannot be listed).
std::vector<fs::path> rank_parts(const fs::path& dir) {
  std::vector<fs::path> parts;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (is_rank_part(*it)) parts.push_back(it->path());
  std::sort(parts.begin(), parts.end());
  return parts;
}

std::optional<std::string> read_file(const fs::path& p) {
  require_regular_file(p.string());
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
  for (const fs::path& part : rank_parts(dir))
    for (const Marker& m : kPartMarkers)
      if (fs::exists(part / m.file, ec)) return FolderResults{m.kind, (part / m.file).string()};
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
  if (!c.force) return;
  for (const Marker& m : kMarkers)
    if (m.kind != c.mine && fs::is_regular_file(dir / m.file, ec)) fs::remove(dir / m.file, ec);
  // Another command's MPI parts would be read back as parts of the new results.
  for (const fs::path& part : rank_parts(dir))
    for (const Marker& m : kPartMarkers)
      if (m.kind != c.mine && fs::exists(part / m.file, ec)) {
        fs::remove_all(part, ec);
        if (ec)
          throw InputError(part.string(), "--force",
                           "cannot remove the old results: " + ec.message());
        break;
      }
}

}  // namespace esv
