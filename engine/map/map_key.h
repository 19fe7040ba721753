// MapKey: one numeric campaign key a map varies, resolved once from its path (with a did-you-mean
// hint for an unknown one) so that setting it at every grid point is a plain switch, no parsing.
//
// Paths (docs: README.md "esv map"):
//   scalar keys    algorithm.epsilon, plant.output_delay, plant.mu, plant.kappa, plant.Q_M,
//                  plant.h_m, plant.h_M
//   vector keys    algorithm.gains, algorithm.amplitudes, plant.input_delays, guarantee.sigma0,
//                  guarantee.sigma, written as
//                    name[i]   entry i, 1-based channel index (channel i = row i of U)
//                    name[*]   every entry set to the value (the bare name means the same)
//                    name*     every entry multiplied by the value (a factor > 0: keeps ratios
//                              and signs, e.g. all gains scaled together)
// The valid values are those of io/campaign_file.cpp (e.g. gains non-zero, delays > 0).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/campaign_spec.h"

namespace esv::map {

enum class KeyField {
  Epsilon,
  OutputDelay,
  Mu,
  Kappa,
  QM,
  HLow,
  HHigh,  // scalars
  Gains,
  Amplitudes,
  InputDelays,
  Sigma0,
  Sigma,  // vectors
};

enum class VectorMode { Scalar, Entry, All, Scale };

struct MapKey {
  std::string path;  // as written on the command line
  KeyField field = KeyField::Epsilon;
  VectorMode mode = VectorMode::Scalar;
  int index = -1;  // 0-based entry for VectorMode::Entry

  // Why `value` is outside the key's valid values for this campaign, or nullopt.
  std::optional<std::string> invalid_value(const CampaignSpec& spec, double value) const;
  // Sets the key to `value` in `spec` (derived fields kept consistent: h_m/h_M -> H̄, κ).
  void apply(CampaignSpec& spec, double value) const;
  // Whether the key is the dither period (the map then simulates at its value).
  bool is_epsilon() const { return field == KeyField::Epsilon; }
  // Whether the key changes a delay (the delay frontier is reported for it).
  bool is_delay() const { return field == KeyField::OutputDelay || field == KeyField::InputDelays; }
};

// Resolves `path` against the campaign (vector length n, which keys its theorem uses).
// Throws InputError(option, path, reason) for an unknown key (did-you-mean), a bad index, or a key
// the campaign's theorem does not use (e.g. plant.mu for the sampled-data results).
MapKey resolve_key(const std::string& path, const CampaignSpec& spec, const std::string& option);

// Every key name the registry knows (for messages and docs).
std::vector<std::string> known_key_names();

}  // namespace esv::map
