#pragma once
// Runs the shoal executable as a user would: stdout captured, stderr to a
// file, exit code decoded. Shared by the CLI test files.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace shoal::test {

struct Outcome {
  int code;
  std::string out, err;
};

inline std::filesystem::path cli_scratch(const std::string& name = "") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "shoal_cli_test";
  std::filesystem::create_directories(dir);
  return name.empty() ? dir : dir / name;
}

// The binary with `args`, run from `cwd` (empty: the test's working folder),
// as a shell would: stdout captured, stderr to a file, exit code decoded.
inline Outcome run_shoal_in(const std::filesystem::path& cwd, const std::string& args) {
  const std::string err_file = (cli_scratch() / ("err" + std::to_string(::getpid()))).string();
  std::string quoted_cwd = "'";
  for (char c : cwd.string()) quoted_cwd += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted_cwd += "'";
  const std::string cmd =
      (cwd.empty() ? std::string() : "cd " + quoted_cwd + " && ") + SHOAL_EXE + " " + args + " 2>" + err_file;
  Outcome r{};
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

inline Outcome run_shoal(const std::string& args) { return run_shoal_in({}, args); }

}  // namespace shoal::test
