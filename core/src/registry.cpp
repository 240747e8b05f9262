#include "ocelot/registry.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ocelot/error.hpp"

namespace fs = std::filesystem;

namespace ocelot {

namespace {

const char* machineName(unsigned machine) {
  switch (machine) {
    case EM_X86_64:
      return "x86-64";
    case EM_386:
      return "i386";
    case EM_AARCH64:
      return "AArch64";
    case EM_ARM:
      return "ARM";
    case EM_RISCV:
      return "RISC-V";
    case EM_PPC64:
      return "PowerPC64";
    case EM_PPC:
      return "PowerPC";
    case EM_S390:
      return "s390";
    case EM_MIPS:
      return "MIPS";
  }
  return nullptr;
}

// "x86-64, 64-bit, little-endian" from an ELF identification and machine number.
std::string elfTarget(const unsigned char* ident, unsigned machine) {
  const char* m = machineName(machine);
  return (m ? std::string(m) : "machine " + std::to_string(machine)) + ", " +
         (ident[EI_CLASS] == ELFCLASS64   ? "64-bit"
          : ident[EI_CLASS] == ELFCLASS32 ? "32-bit"
                                          : "unknown class") +
         ", " +
         (ident[EI_DATA] == ELFDATA2LSB   ? "little-endian"
          : ident[EI_DATA] == ELFDATA2MSB ? "big-endian"
                                          : "unknown byte order");
}

// The ELF header of the core library as mapped in this process: the class, byte order and
// machine a plugin must have.
const ElfW(Ehdr) & processElfHeader() {
  Dl_info info;
  if (!dladdr(reinterpret_cast<void*>(&PluginRegistry::coreAbiTag), &info) || !info.dli_fbase)
    throw PluginError("cannot locate the core library's own ELF header (dladdr failed)");
  return *static_cast<const ElfW(Ehdr)*>(info.dli_fbase);
}

bool fitsIn(uint64_t offset, uint64_t count, uint64_t entry_size, uint64_t file_size) {
  if (offset > file_size) return false;
  return entry_size == 0 || count <= (file_size - offset) / entry_size;
}

struct ElfInspection {
  std::string problem;   // why the file cannot be given to dlopen; empty when it can
  std::string build_id;  // the GNU build id in hex; empty when the library has none
};

std::string hex(const unsigned char* p, size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (size_t i = 0; i < n; ++i) out += std::string{digits[p[i] >> 4], digits[p[i] & 15]};
  return out;
}

// The NT_GNU_BUILD_ID note among the notes of one PT_NOTE segment.
std::string buildIdIn(const std::vector<unsigned char>& notes) {
  auto align4 = [](uint64_t n) { return (n + 3) & ~uint64_t(3); };
  size_t at = 0;
  while (at + sizeof(ElfW(Nhdr)) <= notes.size()) {
    ElfW(Nhdr) nh;
    std::memcpy(&nh, notes.data() + at, sizeof nh);
    const uint64_t name_at = at + sizeof nh, desc_at = name_at + align4(nh.n_namesz);
    if (desc_at + nh.n_descsz > notes.size()) break;
    if (nh.n_type == NT_GNU_BUILD_ID && nh.n_namesz == 4 &&
        std::memcmp(notes.data() + name_at, "GNU", 4) == 0)
      return hex(notes.data() + desc_at, nh.n_descsz);
    at = desc_at + align4(nh.n_descsz);
  }
  return "";
}

// Why `path` cannot be given to dlopen ("" when it can), and its build id. glibc maps a library's
// segments as its program headers say: a file shorter than they claim faults (SIGBUS) inside dlopen
// instead of failing, and one for another machine is reported as "No such file or directory". So
// check the file type, the ELF identification against this process, and that the header tables and
// every segment lie inside the file, before dlopen sees it.
std::string elfProblem(const std::string& path, std::string& build_id) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::string("cannot open it: ") + std::strerror(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st;
  if (::fstat(fd, &st) != 0) return std::string("cannot stat it: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "it is not a regular file";
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  auto readAt = [&](void* buf, size_t n, uint64_t offset) {
    return ::pread(fd, buf, n, static_cast<off_t>(offset)) == static_cast<ssize_t>(n);
  };
  ElfW(Ehdr) eh;
  std::memset(&eh, 0, sizeof eh);
  if (size < EI_NIDENT || !readAt(eh.e_ident, EI_NIDENT, 0) ||
      std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    return "it is not an ELF shared library (no ELF magic number at its start; " +
           std::to_string(size) + " bytes)";
  // Elf32 and Elf64 headers both hold e_machine at offset 18, in the file's byte order.
  const ElfW(Ehdr)& self = processElfHeader();
  uint16_t machine = 0;
  if (size >= 20) readAt(&machine, 2, 18);
  if (eh.e_ident[EI_DATA] != self.e_ident[EI_DATA])
    machine = static_cast<uint16_t>((machine >> 8) | (machine << 8));
  if (eh.e_ident[EI_CLASS] != self.e_ident[EI_CLASS] ||
      eh.e_ident[EI_DATA] != self.e_ident[EI_DATA] || machine != self.e_machine)
    return "it is built for another architecture (" + elfTarget(eh.e_ident, machine) +
           "); this process is " + elfTarget(self.e_ident, self.e_machine);
  if (size < sizeof eh || !readAt(&eh, sizeof eh, 0))
    return "it is truncated: " + std::to_string(size) + " bytes, shorter than an ELF header";
  if (eh.e_type != ET_DYN)
    return std::string("it is an ELF ") +
           (eh.e_type == ET_EXEC  ? "executable"
            : eh.e_type == ET_REL ? "object file (.o)"
                                  : "file of type " + std::to_string(eh.e_type)) +
           ", not a shared library";
  if (eh.e_phentsize != sizeof(ElfW(Phdr)) || eh.e_phnum == 0)
    return "its ELF header is damaged (" + std::to_string(eh.e_phnum) + " program headers of " +
           std::to_string(eh.e_phentsize) + " bytes)";
  const std::string truncated = "it is truncated or damaged: " + std::to_string(size) + " bytes, ";
  if (!fitsIn(eh.e_phoff, eh.e_phnum, eh.e_phentsize, size))
    return truncated + "but its program headers end at byte " +
           std::to_string(eh.e_phoff + uint64_t(eh.e_phnum) * eh.e_phentsize);
  std::vector<ElfW(Phdr)> ph(eh.e_phnum);
  if (!readAt(ph.data(), ph.size() * sizeof(ElfW(Phdr)), eh.e_phoff))
    return "cannot read its program headers";
  // The build id first: an index is matched to its library by it, even to a damaged one.
  for (const auto& p : ph) {
    if (p.p_type != PT_NOTE || p.p_filesz > (1u << 16)) continue;
    std::vector<unsigned char> notes(p.p_filesz);
    if (readAt(notes.data(), notes.size(), p.p_offset)) build_id = buildIdIn(notes);
    if (!build_id.empty()) break;
  }
  if (eh.e_shoff != 0 &&
      !fitsIn(eh.e_shoff, std::max<uint64_t>(eh.e_shnum, 1), eh.e_shentsize, size))
    return truncated + "but its section headers end at byte " +
           std::to_string(eh.e_shoff +
                          uint64_t(std::max<uint64_t>(eh.e_shnum, 1)) * eh.e_shentsize);
  bool dynamic = false;
  for (size_t i = 0; i < ph.size(); ++i) {
    if (ph[i].p_type == PT_DYNAMIC) dynamic = true;
    if (!fitsIn(ph[i].p_offset, 1, ph[i].p_filesz, size))
      return truncated + "but its segment " + std::to_string(i) + " ends at byte " +
             std::to_string(uint64_t(ph[i].p_offset) + ph[i].p_filesz);
  }
  if (!dynamic) return "it has no dynamic segment (not a loadable shared library)";
  return "";
}

ElfInspection inspectElf(const std::string& path) {
  ElfInspection out;
  out.problem = elfProblem(path, out.build_id);
  return out;
}

}  // namespace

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
  libraries_.clear();
  discovered_ = false;
}

std::string PluginRegistry::indexPath(const std::string& library_path) {
  return library_path + ".index";
}

namespace {

const char* kIndexMagic = "ocelot-plugin-index 1";

bool kindFromName(const std::string& name, PluginKind& kind) {
  for (auto k : allPluginKinds())
    if (name == pluginKindName(k)) {
      kind = k;
      return true;
    }
  return false;
}

// The classes an index lists, when the index is well formed, is the index of a library of this
// file name and names `build_id`; otherwise false (the library is then scanned).
bool readIndex(const std::string& index_path, const std::string& library_name,
               const std::string& build_id,
               std::vector<std::pair<PluginKind, std::string>>& classes) {
  std::ifstream in(index_path);
  if (!in || build_id.empty()) return false;
  std::string line;
  if (!std::getline(in, line) || line != kIndexMagic) return false;
  bool library_ok = false, build_id_ok = false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key, a, b, rest;
    ls >> key;
    if (key.empty() || key[0] == '#') continue;
    if (!(ls >> a) || (ls >> b && key != "class") || (ls >> rest)) return false;
    if (key == "library") {
      library_ok = a == library_name;
    } else if (key == "build-id") {
      build_id_ok = a == build_id;
    } else if (key == "class") {
      PluginKind kind;
      if (b.empty() || !kindFromName(a, kind)) return false;
      classes.emplace_back(kind, b);
    } else {
      return false;
    }
  }
  return library_ok && build_id_ok;
}

}  // namespace

std::string PluginRegistry::indexText(const std::string& library_path) {
  const ElfInspection elf = inspectElf(library_path);
  PluginRegistry r;
  r.loadLibrary(library_path);
  if (elf.build_id.empty())
    throw PluginError("plugin library " + library_path +
                      " has no GNU build id, which its index must name (link it with "
                      "-Wl,--build-id, as ocelot_add_plugin does)");
  std::ostringstream os;
  os << kIndexMagic << "\n"
     << "# The classes of this plugin library, so that ocelot loads it only for a config that\n"
     << "# uses one of them. Written at build time by ocelot-plugin-index (ocelot_add_plugin);\n"
     << "# ignored unless the build id is the library's.\n"
     << "library " << fs::path(library_path).filename().string() << "\n"
     << "build-id " << elf.build_id << "\n";
  for (const PluginClass* c : r.classes())
    os << "class " << pluginKindName(c->kind) << " " << c->name << "\n";
  return os.str();
}

void PluginRegistry::discover() {
  if (discovered_) return;
  discovered_ = true;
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
      if (!seen.insert(name).second) continue;  // an earlier directory takes precedence
      Library lib;
      lib.path = fs::absolute(f).string();
      std::error_code index_ec;
      if (fs::is_regular_file(indexPath(lib.path), index_ec))
        lib.indexed =
            readIndex(indexPath(lib.path), name, inspectElf(lib.path).build_id, lib.index);
      if (!lib.indexed) lib.index.clear();
      lib.tried =
          std::find(loaded_files_.begin(), loaded_files_.end(), lib.path) != loaded_files_.end();
      libraries_.push_back(std::move(lib));
    }
  }
}

void PluginRegistry::tryLoad(Library& lib) {
  if (lib.tried) return;
  lib.tried = true;
  try {
    loadLibrary(lib.path);
  } catch (const std::exception& e) {
    lib.failure = e.what();
  }
}

std::vector<PluginLoadFailure> PluginRegistry::loadAllAvailable() {
  discover();
  std::vector<PluginLoadFailure> failures;
  for (auto& lib : libraries_) {
    tryLoad(lib);
    if (!lib.failure.empty()) failures.push_back({lib.path, lib.failure});
  }
  return failures;
}

void PluginRegistry::loadAll() {
  const auto failures = loadAllAvailable();
  if (failures.empty()) return;
  std::string msg = failures.size() == 1
                        ? ""
                        : std::to_string(failures.size()) + " plugin libraries cannot be loaded:\n";
  for (const auto& f : failures) msg += (failures.size() == 1 ? "" : "  ") + f.message + "\n";
  msg.pop_back();
  throw PluginError(msg);
}

void PluginRegistry::loadProviderOf(const std::string& name) {
  discover();
  std::vector<Library*> listed;
  for (auto& lib : libraries_)
    for (const auto& [kind, n] : lib.index)
      if (n == name) listed.push_back(&lib);
  if (listed.size() > 1)
    throw PluginError("two plugin libraries list the name '" + name +
                      "' in their index: " + listed[0]->path + " and " + listed[1]->path);
  if (listed.size() == 1) {
    Library& lib = *listed.front();
    tryLoad(lib);
    if (!lib.failure.empty())
      throw PluginError("plugin '" + name + "' is in " + lib.path +
                        " (its index says so), which cannot be loaded:\n  " + lib.failure);
    if (classes_.count(name)) return;
  }
  for (auto& lib : libraries_) {
    if (lib.indexed || lib.tried) continue;
    tryLoad(lib);
    if (classes_.count(name)) return;
  }
}

void PluginRegistry::loadLibrary(const std::string& path) {
  if (std::find(loaded_files_.begin(), loaded_files_.end(), path) != loaded_files_.end()) return;
  const std::string refused = "cannot load plugin library " + path + ": ";
  if (const std::string problem = inspectElf(path).problem; !problem.empty())
    throw PluginError(refused + problem);
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    throw PluginError(refused + (err ? err : "unknown error") +
                      "\n(a missing dependency of the plugin shows up here too; search path: " +
                      [&] {
                        std::string s;
                        for (const auto& d : search_path_) s += (s.empty() ? "" : ":") + d;
                        return s;
                      }() +
                      ")");
  }
  // A refused library stays mapped like the others: its initialisers have run, and code they
  // registered elsewhere may still be referenced.
  handles_.push_back(handle);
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
  const std::string bad = "plugin library " + path + " has an invalid descriptor: ";
  if (!d) throw PluginError(bad + OCELOT_PLUGIN_ENTRY_SYMBOL + "() returned a null pointer");
  if (d->struct_version != 1)
    throw PluginError(bad + "descriptor version " + std::to_string(d->struct_version) +
                      ", this ocelot reads version 1 (rebuild the plugin against this ocelot)");
  if (!d->abi_tag) throw PluginError(bad + "its ABI tag is a null pointer");
  if (std::string(d->abi_tag) != coreAbiTag())
    throw PluginError("plugin library " + path +
                      " was built for a different ABI and is refused:\n" +
                      "  plugin ABI: " + d->abi_tag + "\n" + "  core ABI:   " + coreAbiTag() +
                      "\nrebuild the plugin against this ocelot (same version, compiler, Eigen "
                      "and alignment flags)");
  if (!d->register_classes) throw PluginError(bad + "its register_classes is a null pointer");

  // Classes are collected first and added only when the whole library registered cleanly, so a
  // library that fails half-way leaves nothing behind.
  std::vector<PluginClass> staged;
  staging_ = &staged;
  current_library_ = path;
  try {
    d->register_classes(this);
  } catch (const std::exception& e) {
    staging_ = nullptr;
    current_library_.clear();
    throw PluginError("plugin library " + path +
                      " failed while registering its classes: " + e.what());
  } catch (...) {
    staging_ = nullptr;
    current_library_.clear();
    throw PluginError("plugin library " + path +
                      " failed while registering its classes (a non-standard exception)");
  }
  staging_ = nullptr;
  std::vector<std::string> added;
  try {
    for (auto& cls : staged) {
      const std::string name = cls.name;
      add(std::move(cls));
      added.push_back(name);
    }
  } catch (...) {
    for (const auto& name : added) classes_.erase(name);
    current_library_.clear();
    throw;
  }
  current_library_.clear();
  loaded_files_.push_back(path);
}

void PluginRegistry::add(PluginClass cls) {
  if (staging_) {
    staging_->push_back(std::move(cls));
    return;
  }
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

bool PluginRegistry::has(PluginKind kind, const std::string& name) {
  if (!classes_.count(name)) {
    try {
      loadProviderOf(name);
    } catch (const PluginError&) {
      return false;
    }
  }
  auto it = classes_.find(name);
  return it != classes_.end() && it->second.kind == kind;
}

std::string PluginRegistry::lookupError(PluginKind kind, const std::string& name,
                                        const std::string& where) const {
  std::set<std::string> names;
  for (const auto& [n, c] : classes_)
    if (c.kind == kind) names.insert(n);
  for (const auto& lib : libraries_)
    for (const auto& [k, n] : lib.index)
      if (k == kind) names.insert(n);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string near = closestMatch(name, {names.begin(), names.end()});
  std::string msg = where + "unknown " + pluginKindName(kind) + " plugin '" + name + "'" +
                    (near.empty() ? "" : "; did you mean '" + near + "'?") + "\navailable " +
                    pluginKindName(kind) + " plugins: " + (list.empty() ? "none" : list);
  std::string failed;
  for (const auto& lib : libraries_)
    if (!lib.failure.empty()) failed += "\n  " + lib.failure;
  if (!failed.empty())
    msg += "\nplugin libraries that cannot be loaded (one of them may hold it):" + failed;
  std::string path;
  for (const auto& d : search_path_) path += (path.empty() ? "" : ":") + d;
  return msg + "\nsearch path: " + path;
}

const PluginClass& PluginRegistry::get(PluginKind kind, const std::string& name,
                                       const std::string& where) {
  const std::string prefix = where.empty() ? "" : where + ": ";
  if (!classes_.count(name)) {
    try {
      loadProviderOf(name);
    } catch (const PluginError& e) {
      throw PluginError(prefix + e.what());
    }
  }
  auto it = classes_.find(name);
  if (it == classes_.end()) throw PluginError(lookupError(kind, name, prefix));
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
