// shoal: one executable, subcommands per module. Exit codes (cli/exit_codes.h):
// 0 success, 3 the command ran and its result is negative (a failed mission,
// a certificate that does not hold), 2 bad input (one message on stderr naming
// file, line or key; nothing written), 1 internal error.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "common/input_error.h"

int main(int argc, char** argv) {
  CLI::App app{"shoal: hybrid control of multi-AUV survey missions"};
  app.require_subcommand(1);
  app.footer(shoal::cli::kExitCodesHelp);
  app.set_version_flag("--version", "shoal 0.1.0");
  shoal::cli::add_des_commands(app);
  shoal::cli::add_motion_commands(app);
  shoal::cli::add_run_command(app);
  shoal::cli::add_vehicle_commands(app);
  shoal::cli::add_design_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own failure (its report says why), e.g. a certificate that does not hold
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "shoal: {}\n", e.what());
    return 2;
  } catch (const shoal::InputError& e) {
    fmt::print(stderr, "shoal: {}\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "shoal: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "shoal: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
