#pragma once
// Shared body of the parser fuzzers: a parser may refuse input only with an
// InputError; whatever it accepts must survive a write/read round trip
// unchanged. Anything else (crash, other exception, sanitizer report) is a bug.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "des/automaton.h"
#include "common/input_error.h"

namespace shoal::des::fuzz {

inline bool same(const Automaton& a, const Automaton& b) {
  if (a.num_states() != b.num_states() || a.num_events() != b.num_events() || a.initial() != b.initial()) return false;
  for (StateId s = 0; s < a.num_states(); ++s) {
    if (a.state_name(s) != b.state_name(s) || a.marked(s) != b.marked(s)) return false;
  }
  for (EventId e = 0; e < a.num_events(); ++e) {
    if (a.events().name(e) != b.events().name(e) || a.events().controllable(e) != b.events().controllable(e)) return false;
  }
  return a.transitions() == b.transitions();
}

template <class Parse, class Write>
int round_trip(const std::uint8_t* data, std::size_t size, Parse parse, Write write) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Automaton a;
  try {
    a = parse(text, "fuzz-input");
  } catch (const InputError&) {
    return 0;
  }
  std::string out;
  try {
    out = write(a);
  } catch (const InputError&) {
    return 0;  // a format may be unable to represent what another accepted
  }
  const Automaton b = parse(out, "fuzz-roundtrip");  // must not throw
  if (!same(a, b)) std::abort();
  return 0;
}

}  // namespace shoal::des::fuzz
