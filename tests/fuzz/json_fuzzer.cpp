// JsonDocument::parse, and the line scan that places a field in error
// messages (it re-reads the text, so it sees what the parser accepted).
#include "projection/core/json.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dome::fuzz::parse([&] {
    const dome::JsonDocument doc =
        dome::JsonDocument::parse(std::string(dome::fuzz::text_of(data, size)), "f.json");
    const dome::JsonValue root = doc.root();
    if (!root.is_object()) return;
    for (const std::string& key : root.keys()) {
      doc.line_of(key);
      const dome::JsonValue v = root[key];
      if (v.json().is_array() && !v.json().empty()) doc.line_of(dome::json_path(key, v.json().size() - 1));
    }
  });
  return 0;
}
