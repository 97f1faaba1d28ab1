// libFuzzer target: the command-line value parsers (cli/arguments.h) on
// fuzzed text and fuzzed ranges. Their contract: a value they return is
// finite and inside the range it was checked against (a seed or an integer
// reads back to the same text's value); anything else is refused with a
// shoal::InputError whose message names the option. Any other exception, a
// returned value outside its range, a crash or a sanitizer report is a bug.
//
// Input layout: byte 0 picks the parser; then, for parse_number and
// parse_list, 2 x 8 bytes of range bounds (raw doubles: NaN, infinities and
// reversed ranges included) and one byte of open/closed flags per range; the
// rest is the text.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "cli/arguments.h"
#include "common/input_error.h"

namespace {

using shoal::cli::Range;

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  double number() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = (bits << 8) | byte();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  Range range() {
    Range r;
    r.lo = number();
    r.hi = number();
    const std::uint8_t flags = byte();
    r.lo_open = flags & 1;
    r.hi_open = flags & 2;
    return r;
  }
  std::string_view rest() const { return {reinterpret_cast<const char*>(p), n}; }
};

void check_number(double v, const Range& r) {
  if (!std::isfinite(v) || !r.contains(v)) std::abort();
}

// The message of every refusal names the option it was given.
template <class F>
void refused_only_with_input_error(std::string_view option, F&& f) {
  try {
    f();
  } catch (const shoal::InputError& e) {
    if (std::string_view(e.what()).find(option) == std::string_view::npos) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in{data, size};
  const std::uint8_t which = in.byte() % 4;
  switch (which) {
    case 0: {
      const Range r = in.range();
      const std::string text(in.rest());
      refused_only_with_input_error("--number", [&] { check_number(shoal::cli::parse_number("--number", text, r, "m"), r); });
      break;
    }
    case 1: {
      const std::string text(in.rest());
      refused_only_with_input_error("--seed", [&] {
        const std::uint64_t v = shoal::cli::parse_seed("--seed", text);
        if (std::to_string(v) != text && (text.empty() || text.front() != '0')) std::abort();
      });
      break;
    }
    case 2: {
      long long lo = 0, hi = 0;
      for (int i = 0; i < 8; ++i) lo = static_cast<long long>((static_cast<std::uint64_t>(lo) << 8) | in.byte());
      for (int i = 0; i < 8; ++i) hi = static_cast<long long>((static_cast<std::uint64_t>(hi) << 8) | in.byte());
      const std::string text(in.rest());
      refused_only_with_input_error("--integer", [&] {
        const long long v = shoal::cli::parse_integer("--integer", text, lo, hi);
        if (v < lo || v > hi) std::abort();
      });
      break;
    }
    default: {
      const std::size_t count = in.byte() % 8;
      std::vector<shoal::cli::Component> components;
      static const char* const kNames[] = {"x", "y", "psi", "u", "v", "r", "a", "b"};
      for (std::size_t i = 0; i < count; ++i) components.push_back({kNames[i], in.range(), "m"});
      const std::string text(in.rest());
      refused_only_with_input_error("--list", [&] {
        const std::vector<double> v = shoal::cli::parse_list("--list", text, components);
        if (v.size() != components.size()) std::abort();
        for (std::size_t i = 0; i < v.size(); ++i) check_number(v[i], components[i].range);
      });
      break;
    }
  }
  return 0;
}
