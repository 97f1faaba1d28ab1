#pragma once
// The one error type for bad input: it carries where (file, line) and what.
// Parsers and checked entry points throw it at the boundary; the CLI turns it
// into one message and exit code 2. The algorithms below the boundary assume
// valid input and never throw it.
#include <stdexcept>
#include <string>

namespace shoal {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string problem);

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0 when the problem has no single line
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string problem_;
};

}  // namespace shoal
