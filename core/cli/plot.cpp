#include <iostream>

#include "commands.hpp"

namespace ocelot::cli {

int cmdPlot(const std::vector<std::string>& args) {
  (void)args;
  std::cerr << "ocelot plot: not implemented yet\n";
  return 1;
}

}  // namespace ocelot::cli
