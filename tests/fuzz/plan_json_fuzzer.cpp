// libFuzzer target: reading a plan / trajectory JSON. The reader of `check --trajectory` is
// still in the CLI (src/cli/check_command.cpp), so this fuzzes what it is built on: the JSON
// guard (size, depth, duplicate keys) and nlohmann's parse, then a walk that shows every
// value the way error messages do.
#include <cstddef>
#include <cstdint>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/io/json_guard.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json doc = multiarm::io::parseJson(text, "fuzz.json");
    volatile std::size_t shown = multiarm::io::shownJson(doc).size();
    if (doc.is_structured()) {
      for (const auto& item : doc.items()) shown = shown + multiarm::io::shownJson(item.value()).size();
    }
    shown = shown + doc.dump().size();  // the depth cap keeps nlohmann's recursive dump shallow
  } catch (const multiarm::Error&) {
  }
  return 0;
}
