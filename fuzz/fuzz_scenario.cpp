// libFuzzer target: the scenario reader (scenario/scenario_io.h) on fuzzed
// text, with only the built-in copies to resolve references (independent of
// the files on disk). A scenario is refused only with an InputError; one it
// accepts is written back (write_scenario) and must read back to an equal
// scenario. Anything else (another exception, a crash, a sanitizer report)
// is a bug. Seeds: the project's scenarios/*.yaml.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/input_error.h"
#include "scenario/scenario_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sc = shoal::scenario;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const sc::ResourceResolver resolver = sc::ResourceResolver::builtin_only();
  sc::Scenario s;
  try {
    s = sc::parse_scenario(text, "fuzz.yaml", resolver);
  } catch (const shoal::InputError&) {
    return 0;
  }
  const sc::Scenario back = sc::parse_scenario(sc::write_scenario(s), "fuzz-echo.yaml", resolver);  // must not throw
  if (!sc::differences(s, back).empty()) std::abort();
  return 0;
}
