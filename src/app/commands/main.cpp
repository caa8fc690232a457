// rbpf-slam: map, live, evaluate, simulate.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "app/commands/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"rbpf-slam: 2D laser SLAM with a Rao-Blackwellized particle filter"};
  app.require_subcommand(1);
  rbpf::add_map_command(app);
  rbpf::add_eval_command(app);
  rbpf::add_simulate_command(app);
  rbpf::add_live_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rbpf-slam: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
