// libFuzzer target: scene parsing and validation, the code every input file
// goes through. The input is a scene's TOML text, optionally followed by a
// line "---" and KEY=VALUE overrides, one per line (what --set gives).
// The contract: bad input of any kind leaves through InputError (the
// program's exit code 2 with a message); any other exception, a crash, a
// hang or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/scene/config.hpp"
#include "core/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::string overrides;
  if (const auto cut = text.find("\n---\n"); cut != std::string::npos) {
    overrides = text.substr(cut + 5);
    text.resize(cut);
  }
  try {
    reefsph::Config cfg = reefsph::Config::from_string(text, "fuzz.toml");
    std::istringstream lines(overrides);
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) cfg.set(line);
    const reefsph::Scene sc = reefsph::read_scene(cfg);
    // The derived values every run computes first.
    volatile double dt = sc.dt();
    volatile long steps = sc.steps() + sc.settle_steps();
    (void)dt;
    (void)steps;
  } catch (const reefsph::InputError&) {
    // Bad input, refused with a message: the expected way out.
  }
  return 0;
}
