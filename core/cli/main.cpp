// The ocelot command-line tool.
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"

namespace {

const char* kUsage =
    "ocelot: plugin-based optimal control for contact-rich trajectory optimization\n"
    "\n"
    "usage: ocelot <command> [options]\n"
    "\n"
    "commands:\n"
    "  plugins [--json|--markdown]     list every plugin found, with its parameters\n"
    "  validate CONFIG [--set K=V]...  check a config without solving\n"
    "  run CONFIG --output DIR [--set K=V]... [--single-horizon]\n"
    "                                  solve (or run the receding horizon), writing\n"
    "                                  DIR/summary.json and DIR/trajectory.csv\n"
    "  check CONFIG [--seed N]         compare every plugin's derivatives with finite\n"
    "                                  differences\n"
    "  plot DIR                        write the paper's figures of a run into DIR/plots/\n"
    "  view DIR                        write DIR/replay.html, a 3D replay of a run (three.js)\n"
    "\n"
    "Run 'ocelot <command> --help' for a command's options.\n"
    "Plugins are searched in the config's plugin_path, then $OCELOT_PLUGIN_PATH, then\n"
    "the installation's plugin directory.\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  if (cmd == "plugins") return ocelot::cli::cmdPlugins(args);
  if (cmd == "validate") return ocelot::cli::cmdValidate(args);
  if (cmd == "run") return ocelot::cli::cmdRun(args);
  if (cmd == "check") return ocelot::cli::cmdCheck(args);
  if (cmd == "plot") return ocelot::cli::cmdPlot(args);
  if (cmd == "view") return ocelot::cli::cmdView(args);
  std::cerr << "ocelot: unknown command '" << cmd << "'\n\n" << kUsage;
  return 2;
}
