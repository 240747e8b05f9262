// ocelot-plugin-index LIBRARY: writes LIBRARY.index, the classes of a plugin library with its
// build id, so that the registry loads the library only for configs that use one of them
// (core/include/ocelot/registry.hpp). Run at build time by ocelot_add_plugin
// (cmake/OcelotPlugin.cmake); a library that cannot be loaded fails its own build here.
#include <iostream>
#include <string>

#include "ocelot/output.hpp"
#include "ocelot/registry.hpp"

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]).rfind("-", 0) == 0) {
    std::cerr << "usage: ocelot-plugin-index LIBRARY   (writes LIBRARY.index)\n";
    return 2;
  }
  try {
    const std::string library = argv[1];
    ocelot::writeFileAtomic(ocelot::PluginRegistry::indexPath(library),
                            ocelot::PluginRegistry::indexText(library));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ocelot-plugin-index: error: " << e.what() << "\n";
    return 1;
  }
}
