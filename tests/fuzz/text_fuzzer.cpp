// The parsers of single fields, all on the same text: numbers and number
// lists (projection/core/text.h), theodolite angles (calib/survey.h) and
// commands (sim2d/control/command.h).
#include "calib/survey.h"
#include "projection/core/text.h"
#include "sim2d/control/command.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(dome::fuzz::text_of(data, size));
  double value = 0;
  dome::parse_finite_double(text, &value);
  dome::parse_angle_deg(text);
  dome::split_list(text);
  dome::sim::control::parse_command(text);
  dome::fuzz::parse([&] { dome::parse_number_list(text, "list"); });
  dome::fuzz::parse([&] { dome::parse_number_list(text, "list", 3, "", ';'); });
  dome::fuzz::parse([&] { dome::sim::control::parse_command_list(text); });
  return 0;
}
