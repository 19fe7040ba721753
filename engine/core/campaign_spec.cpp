#include "core/campaign_spec.h"

namespace esv {

const char* to_string(Theorem t) {
  switch (t) {
    case Theorem::Theorem1: return "theorem1";
    case Theorem::Corollary2: return "corollary2";
    case Theorem::Theorem2: return "theorem2";
    case Theorem::Corollary3: return "corollary3";
  }
  return "?";
}

const char* to_string(ChannelOrder o) {
  switch (o) {
    case ChannelOrder::Aligned: return "aligned";
    case ChannelOrder::Ascending: return "ascending";
    case ChannelOrder::Descending: return "descending";
  }
  return "?";
}

const char* to_string(Dither d) { return d == Dither::Sine ? "sine" : "square"; }

const char* to_string(FormulaVariant v) { return v == FormulaVariant::Proof ? "proof" : "printed"; }

const char* to_string(DelayProfileKind k) {
  switch (k) {
    case DelayProfileKind::None: return "none";
    case DelayProfileKind::Constant: return "constant";
    case DelayProfileKind::Sine: return "sine";
    case DelayProfileKind::Square: return "square";
    case DelayProfileKind::Switching: return "switching";
    case DelayProfileKind::MultiSine: return "multisine";
    case DelayProfileKind::Pieces: return "pieces";
  }
  return "?";
}

const char* to_string(SamplingDesign d) {
  return d == SamplingDesign::MonteCarlo ? "monte_carlo" : "latin_hypercube";
}

}  // namespace esv
