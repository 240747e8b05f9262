#pragma once
// The plugin registry and the dlopen-based loader.
//
// A config names classes; the registry finds each class's library and loads it on first use
// (get, has). The libraries are the libocelot_*.so files of the search path (the first one of a
// file name wins). Next to each, ocelot_add_plugin writes at build time an index,
// `libocelot_<name>.so.index`, listing its classes and the library's build id; a library without
// an index that matches it is found by loading the unindexed libraries one by one, skipping
// broken ones, which are reported only when the name is not found. So a broken library does not
// stop a config that does not use it. Format and rules: docs/design.md, "Plugin loading".
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ocelot/plugin.hpp"

namespace ocelot {

// A library that could not be loaded, and the PluginError's message saying why.
struct PluginLoadFailure {
  std::string path;
  std::string message;
};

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

  // Load every library on the search path that is not loaded yet, skipping the ones that fail;
  // returns those, in search order (`ocelot plugins`).
  std::vector<PluginLoadFailure> loadAllAvailable();
  // loadAllAvailable(), then a PluginError listing every failure, if any.
  void loadAll();
  // Load one library by path. Before dlopen the file is checked (a regular file, an ELF shared
  // library for this process's machine, not truncated), then its descriptor (version, ABI tag,
  // register function); every refusal is a PluginError naming the path. Its classes are added
  // only if all of them register without error.
  void loadLibrary(const std::string& path);

  void add(PluginClass cls) override;

  // Both load the library of `name` if it is not loaded yet.
  bool has(PluginKind kind, const std::string& name);
  // Throws PluginError: unknown name (listing the available ones of that kind, suggesting the
  // closest, and naming the libraries that failed to load), a class of another kind, or a
  // library that the index names for it and that fails to load.
  const PluginClass& get(PluginKind kind, const std::string& name, const std::string& where = "");
  // The classes loaded so far (loadAll first for every class).
  std::vector<const PluginClass*> classes() const;
  std::vector<const PluginClass*> classes(PluginKind kind) const;

  // The ABI tag this core was built with.
  static const char* coreAbiTag();
  // Where the build or install puts plugins.
  static std::string defaultPluginDirectory();
  // The index file of a library: "<library>.index".
  static std::string indexPath(const std::string& library_path);
  // The text of a library's index: loads the library (throwing PluginError as loadLibrary does)
  // and lists its classes with the library's GNU build id, which it must have.
  static std::string indexText(const std::string& library_path);

 private:
  struct Library {
    std::string path;  // absolute
    // The classes its index lists (kind, name); used only when `indexed`, that is when the
    // index is well formed and names the library's build id.
    bool indexed = false;
    std::vector<std::pair<PluginKind, std::string>> index;
    bool tried = false;
    std::string failure;  // why loading failed, when it was tried and failed
  };
  void discover();
  void tryLoad(Library& lib);
  // Load what may hold `name`: the library whose index lists it, else the unindexed ones one by
  // one until it is found.
  void loadProviderOf(const std::string& name);
  std::string lookupError(PluginKind kind, const std::string& name, const std::string& where) const;

  std::vector<std::string> search_path_;
  std::vector<Library> libraries_;
  bool discovered_ = false;
  std::vector<void*> handles_;
  std::map<std::string, PluginClass> classes_;  // key: name (unique across kinds)
  std::string current_library_;
  std::vector<PluginClass>* staging_ = nullptr;  // set while a library registers its classes
  std::vector<std::string> loaded_files_;
};

}  // namespace ocelot
