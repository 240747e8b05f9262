#include "ocelot/registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "ocelot/error.hpp"

namespace fs = std::filesystem;

namespace ocelot {

PluginRegistry::PluginRegistry() {
  setSearchPath({});
}

// Libraries stay loaded for the life of the process: objects they created may
// outlive the registry, and unloading code that is still referenced crashes.
PluginRegistry::~PluginRegistry() = default;

const char* PluginRegistry::coreAbiTag() {
  return OCELOT_ABI_TAG;
}

std::string PluginRegistry::defaultPluginDirectory() {
  // Next to the core library: <libdir>/ocelot/plugins, in the build tree and
  // after installation alike.
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&PluginRegistry::coreAbiTag), &info) && info.dli_fname) {
    const fs::path dir = fs::path(info.dli_fname).parent_path() / "ocelot" / "plugins";
    if (fs::is_directory(dir)) return dir.string();
  }
  if (fs::is_directory(OCELOT_BUILD_PLUGIN_DIR)) return OCELOT_BUILD_PLUGIN_DIR;
  return OCELOT_INSTALL_PLUGIN_DIR;
}

void PluginRegistry::setSearchPath(const std::vector<std::string>& config_dirs) {
  search_path_.clear();
  for (const auto& d : config_dirs)
    if (!d.empty()) search_path_.push_back(d);
  if (const char* env = std::getenv("OCELOT_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) search_path_.push_back(item);
  }
  search_path_.push_back(defaultPluginDirectory());
}

void PluginRegistry::loadAll() {
  std::set<std::string> seen;
  for (const auto& dir : search_path_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("libocelot_", 0) == 0 && entry.path().extension() == ".so")
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const std::string name = f.filename().string();
      if (seen.count(name)) continue;  // an earlier directory takes precedence
      seen.insert(name);
      loadLibrary(fs::absolute(f).string());
    }
  }
}

void PluginRegistry::loadLibrary(const std::string& path) {
  if (std::find(loaded_files_.begin(), loaded_files_.end(), path) != loaded_files_.end()) return;
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    throw PluginError("cannot load plugin library " + path + ": " + (err ? err : "unknown error") +
                      "\n(a missing dependency of the plugin shows up here too; search path: " +
                      [&] {
                        std::string s;
                        for (const auto& d : search_path_) s += (s.empty() ? "" : ":") + d;
                        return s;
                      }() +
                      ")");
  }
  using Entry = const PluginDescriptor* (*)();
  dlerror();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, OCELOT_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    const char* err = dlerror();
    throw PluginError("plugin library " + path + " has no entry point '" +
                      OCELOT_PLUGIN_ENTRY_SYMBOL +
                      "' (was it built with OCELOT_PLUGIN?): " + (err ? err : ""));
  }
  const PluginDescriptor* d = entry();
  if (!d || d->struct_version != 1)
    throw PluginError("plugin library " + path + " has an unsupported descriptor version");
  if (!d->abi_tag || std::string(d->abi_tag) != coreAbiTag())
    throw PluginError("plugin library " + path +
                      " was built for a different ABI and is refused:\n" +
                      "  plugin ABI: " + (d->abi_tag ? d->abi_tag : "(none)") + "\n" +
                      "  core ABI:   " + coreAbiTag() +
                      "\nrebuild the plugin against this ocelot (same version, compiler, Eigen "
                      "and alignment flags)");
  handles_.push_back(handle);
  loaded_files_.push_back(path);
  current_library_ = path;
  d->register_classes(this);
  current_library_.clear();
}

void PluginRegistry::add(PluginClass cls) {
  if (cls.name.empty())
    throw PluginError("a plugin in " + current_library_ + " registers an empty name");
  auto it = classes_.find(cls.name);
  if (it != classes_.end())
    throw PluginError("two plugins register the name '" + cls.name +
                      "': " + (it->second.library.empty() ? "(built in)" : it->second.library) +
                      " (" + pluginKindName(it->second.kind) + ") and " +
                      (current_library_.empty() ? "(built in)" : current_library_) + " (" +
                      pluginKindName(cls.kind) + ")");
  cls.library = current_library_;
  classes_.emplace(cls.name, std::move(cls));
}

bool PluginRegistry::has(PluginKind kind, const std::string& name) const {
  auto it = classes_.find(name);
  return it != classes_.end() && it->second.kind == kind;
}

const PluginClass& PluginRegistry::get(PluginKind kind, const std::string& name,
                                       const std::string& where) const {
  const std::string prefix = where.empty() ? "" : where + ": ";
  auto it = classes_.find(name);
  if (it == classes_.end()) {
    std::vector<std::string> names;
    for (const auto& [n, c] : classes_)
      if (c.kind == kind) names.push_back(n);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    const std::string near = closestMatch(name, names);
    throw PluginError(prefix + "unknown " + pluginKindName(kind) + " plugin '" + name + "'" +
                      (near.empty() ? "" : "; did you mean '" + near + "'?") + "\navailable " +
                      pluginKindName(kind) + " plugins: " + (list.empty() ? "none" : list));
  }
  if (it->second.kind != kind)
    throw PluginError(prefix + "plugin '" + name + "' is " +
                      (pluginKindName(it->second.kind)[0] == 'i' ? "an " : "a ") +
                      pluginKindName(it->second.kind) + " plugin and cannot be used as a " +
                      pluginKindName(kind));
  return it->second;
}

std::vector<const PluginClass*> PluginRegistry::classes() const {
  std::vector<const PluginClass*> out;
  for (auto kind : allPluginKinds())
    for (const auto& [n, c] : classes_)
      if (c.kind == kind) out.push_back(&c);
  return out;
}

std::vector<const PluginClass*> PluginRegistry::classes(PluginKind kind) const {
  std::vector<const PluginClass*> out;
  for (const auto& [n, c] : classes_)
    if (c.kind == kind) out.push_back(&c);
  return out;
}

}  // namespace ocelot
