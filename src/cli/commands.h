#pragma once
#include <CLI/CLI.hpp>

namespace shoal::cli {

// Registers `shoal des ...` on the app.
void add_des_commands(CLI::App& app);
// Registers `shoal follow` and `shoal formation`.
void add_motion_commands(CLI::App& app);
// Registers `shoal run`.
void add_run_command(CLI::App& app);

// Registers `shoal design synth|check|verify`.
void add_design_commands(CLI::App& app);

// Registers `shoal vehicle ...` on the app.
void add_vehicle_commands(CLI::App& app);

}  // namespace shoal::cli
