// libFuzzer harness: the scene parser and checker (apps/scene.h) on arbitrary text. Any input
// must give a list of problems or none, never a crash, a hang or an uncaught exception.
// Built by bench/fuzz.sh (clang, -fsanitize=fuzzer,address,undefined); not part of CI.
#include <cstddef>
#include <cstdint>
#include <string>

#include "apps/scene.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)fourd::scene::check_text(text, "fuzz.toml");
  } catch (const fourd::Error&) {
    // A clean FourD error is an acceptable answer to bad input.
  }
  return 0;
}
