#include "common/input_error.h"

#include <fmt/format.h>

namespace shoal {

namespace {
std::string compose(const std::string& file, int line, const std::string& problem) {
  if (file.empty()) return problem;
  if (line > 0) return fmt::format("{}:{}: {}", file, line, problem);
  return fmt::format("{}: {}", file, problem);
}
}  // namespace

InputError::InputError(std::string file, int line, std::string problem)
    : std::runtime_error(compose(file, line, problem)),
      file_(std::move(file)),
      line_(line),
      problem_(std::move(problem)) {}

}  // namespace shoal
