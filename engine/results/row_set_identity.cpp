#include "results/row_set_identity.h"

#include <fmt/core.h>

#include <charconv>

#include "esv_version.h"

namespace esv {

std::string content_hash(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  return fmt::format("{:016x}", h);
}

RowSetIdentity identity_of(const CampaignSpec& spec) {
  return {spec.content_hash.empty() ? std::string("unhashed") : spec.content_hash,
          spec.sampling.seed, ESV_VERSION};
}

std::string identity_line(const RowSetIdentity& id) {
  return fmt::format("{}campaign={} seed={} esv={}", kIdentityPrefix, id.campaign, id.seed,
                     id.version);
}

std::optional<RowSetIdentity> parse_identity_line(std::string_view line) {
  if (line.substr(0, kIdentityPrefix.size()) != kIdentityPrefix) return std::nullopt;
  line.remove_prefix(kIdentityPrefix.size());
  RowSetIdentity id;
  bool has_campaign = false, has_seed = false, has_version = false;
  while (!line.empty()) {
    const auto space = line.find(' ');
    const std::string_view field = line.substr(0, space);
    line = space == std::string_view::npos ? std::string_view{} : line.substr(space + 1);
    const auto eq = field.find('=');
    if (eq == std::string_view::npos) return std::nullopt;
    const std::string_view key = field.substr(0, eq), value = field.substr(eq + 1);
    if (key == "campaign") {
      id.campaign = std::string(value);
      has_campaign = !value.empty();
    } else if (key == "seed") {
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), id.seed);
      has_seed = ec == std::errc() && end == value.data() + value.size();
    } else if (key == "esv") {
      id.version = std::string(value);
      has_version = !value.empty();
    }
  }
  if (!has_campaign || !has_seed || !has_version) return std::nullopt;
  return id;
}

std::string describe(const RowSetIdentity& id) {
  return fmt::format("campaign {} seed {}, esv {}", id.campaign, id.seed, id.version);
}

}  // namespace esv
