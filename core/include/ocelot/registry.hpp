#pragma once
// The plugin registry and the dlopen-based loader.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/plugin.hpp"

namespace ocelot {

class PluginRegistry : public PluginRegistrar {
 public:
  PluginRegistry();
  ~PluginRegistry() override;
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  // Search order: `config_dirs`, then $OCELOT_PLUGIN_PATH (colon separated),
  // then the build/install plugin directory. Never the current directory.
  void setSearchPath(const std::vector<std::string>& config_dirs);
  const std::vector<std::string>& searchPath() const { return search_path_; }

  // Load every libocelot_*.so found on the search path (first one of a file
  // name wins). Throws PluginError with file and dlerror() on a load failure.
  void loadAll();
  // Load one library by path. Before dlopen the file is checked (a regular file, an ELF shared
  // library for this process's machine, not truncated), then its descriptor (version, ABI tag,
  // register function); every refusal is a PluginError naming the path. Its classes are added
  // only if all of them register without error.
  void loadLibrary(const std::string& path);

  void add(PluginClass cls) override;

  bool has(PluginKind kind, const std::string& name) const;
  // Throws PluginError: unknown name (listing the available ones of that kind
  // and suggesting the closest), or a class of another kind.
  const PluginClass& get(PluginKind kind, const std::string& name,
                         const std::string& where = "") const;
  std::vector<const PluginClass*> classes() const;
  std::vector<const PluginClass*> classes(PluginKind kind) const;

  // The ABI tag this core was built with.
  static const char* coreAbiTag();
  // Where the build or install puts plugins.
  static std::string defaultPluginDirectory();

 private:
  std::vector<std::string> search_path_;
  std::vector<void*> handles_;
  std::map<std::string, PluginClass> classes_;  // key: name (unique across kinds)
  std::string current_library_;
  std::vector<PluginClass>* staging_ = nullptr;  // set while a library registers its classes
  std::vector<std::string> loaded_files_;
};

}  // namespace ocelot
