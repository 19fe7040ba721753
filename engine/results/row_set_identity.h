// What made a set of case rows: the campaign file's content hash, the sampling seed and the esv
// version. cases.csv carries it as its first line ("# esv rows: ..."), so a folder's rows can be
// told apart from another campaign's or another seed's even without DIR/campaign.toml, and
// --resume, the MPI parts and merges refuse rows that another campaign made.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/campaign_spec.h"

namespace esv {

struct RowSetIdentity {
  std::string campaign;  // FNV-1a 64 of the campaign file's bytes, 16 hex digits
  std::uint64_t seed = 0;
  std::string version;  // esv's version

  bool operator==(const RowSetIdentity&) const = default;
};

// The 64-bit FNV-1a hash of `text` as 16 lower-case hex digits.
std::string content_hash(std::string_view text);

RowSetIdentity identity_of(const CampaignSpec& spec);

// "# esv rows: campaign=<hash> seed=<seed> esv=<version>" (no line break).
std::string identity_line(const RowSetIdentity& id);
inline constexpr std::string_view kIdentityPrefix = "# esv rows: ";
// The identity of such a line, or nothing when the line is not one.
std::optional<RowSetIdentity> parse_identity_line(std::string_view line);

// "campaign 0123abcd... seed 7, esv 0.1.0", for messages.
std::string describe(const RowSetIdentity& id);

}  // namespace esv
