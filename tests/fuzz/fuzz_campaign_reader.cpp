// libFuzzer target for the campaign reader: any byte string given as a campaign file
// must end in a CampaignSpec or an InputError, never in a crash, a hang, another exception or a
// sanitizer report. A spec that parses is also resolved as `esv bounds` and `esv simulate` would
// resolve it (guarantee, loop, nominal case), since a value the reader lets through must not
// crash what comes after it either. Built only with -DESV_FUZZ=ON and clang (tests/fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "bounds/guarantee.h"
#include "core/input_error.h"
#include "io/campaign_file.h"
#include "sim/loop_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;  // campaign files are small; larger inputs only slow the search
  const std::string text(reinterpret_cast<const char*>(data), size);
  esv::CampaignSpec spec;
  try {
    spec = esv::parse_campaign(text, "fuzz.toml");
  } catch (const esv::InputError&) {
    return 0;
  }
  try {
    const esv::Guarantee g = esv::compute_guarantee(spec);
    if (g.epsilon > 0) {
      const esv::LoopSpec loop = esv::make_loop_spec(spec, g.epsilon);
      esv::validate(loop, esv::nominal_case(spec));
    }
  } catch (const esv::InputError&) {
  }
  return 0;
}
