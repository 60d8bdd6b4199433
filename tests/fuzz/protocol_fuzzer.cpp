// One line of the TCP protocol (SPEC §10): what any client may send. The
// server cuts lines at '\n', so the harness does too; the ERR reply to a bad
// line must be that one line again, whatever the line held.
#include "sim2d/net/protocol.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view line = dome::fuzz::text_of(data, size);
  line = line.substr(0, line.find('\n'));
  std::string reason;
  if (dome::sim::net::parse_message(line, &reason)) return 0;
  const std::string reply = dome::sim::net::format_err(reason);
  if (reply.find('\n') != reply.size() - 1) __builtin_trap();
  return 0;
}
