// The subcommands of `rbpf-slam`, each registered on the CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

namespace rbpf {

void add_map_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_live_command(CLI::App& app);

}  // namespace rbpf
