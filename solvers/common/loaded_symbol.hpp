#pragma once
// Finding a symbol in a shared library the process has already loaded, by
// part of its file name. Header-only, no ocelot dependencies: the ipopt plugin
// and the LD_PRELOAD MUMPS counter (benchmarks/) both reach MUMPS this way,
// because Ipopt sits in a plugin loaded with RTLD_LOCAL, where RTLD_NEXT may
// not see it.
#include <dlfcn.h>
#include <link.h>

#include <cstring>

namespace ocelot::solvers {

// `symbol` in the first loaded library whose path contains `library`, or
// nullptr when none is loaded or it lacks the symbol. Never loads a library.
inline void* loadedLibrarySymbol(const char* library, const char* symbol) {
  struct Search {
    const char* library;
    const char* found;
  } search{library, nullptr};
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* out) {
        auto* s = static_cast<Search*>(out);
        if (info->dlpi_name && std::strstr(info->dlpi_name, s->library)) {
          s->found = info->dlpi_name;
          return 1;
        }
        return 0;
      },
      &search);
  void* lib = search.found ? dlopen(search.found, RTLD_NOW | RTLD_NOLOAD) : nullptr;
  return lib ? dlsym(lib, symbol) : nullptr;
}

}  // namespace ocelot::solvers
