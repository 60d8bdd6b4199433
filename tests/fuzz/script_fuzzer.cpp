// Drive scripts (`dome sim --script`): parsed, then played to their end, since
// playback is where a command script meets the discrete controller.
#include "sim2d/control/script.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using dome::sim::control::Script;
  dome::fuzz::parse([&] {
    dome::sim::control::ScriptedController c(
        Script::parse(std::string(dome::fuzz::text_of(data, size)), "s.csv"));
    for (const auto& row : c.script().rows) c.update(row.t);
  });
  return 0;
}
