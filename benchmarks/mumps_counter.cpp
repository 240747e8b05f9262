// LD_PRELOAD profiler of MUMPS as Ipopt drives it: the analyses, factorisations
// and solves, their times, and the factorisations' flops and rate, printed to
// stderr at exit. Ipopt 3.11 neither counts MUMPS factorisations nor times them
// apart from the rest of the linear system solve, and an inertia correction
// factorises again within one iteration: this tool says how an Ipopt
// iteration's time splits (docs/walking.md).
//
//   LD_PRELOAD=build/lib/libocelot_mumps_counter.so build/bin/ocelot run CONFIG --output DIR
//
// With OCELOT_MUMPS_DUMP=FILE.mtx it also writes the matrix of the N-th
// factorisation (OCELOT_MUMPS_DUMP_AT=N, default 1) in Matrix Market format,
// with the ICNTL and CNTL that Ipopt set as comment lines, for
// bench_mumps_orderings.
#include <dlfcn.h>
#include <dmumps_c.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "common/loaded_symbol.hpp"

namespace {

using DmumpsEntry = void (*)(DMUMPS_STRUC_C*);

struct JobStats {
  long calls = 0;
  double seconds = 0.0;
};

// MUMPS jobs: 1 analysis, 2 factorisation, 3 solve; everything else (init, end,
// combined jobs) is counted as "other".
JobStats g_analysis, g_factorisation, g_solve, g_other;
long g_min_entries = -1, g_max_entries = 0;
// Floating-point operations of the eliminations (RINFOG(3)): with the time, the
// rate says how close the factorisations come to what the core can do.
double g_factorisation_flops = 0.0;

// The dmumps_c that Ipopt would call: the ipopt plugin's (which forwards to
// MUMPS, skipping analyses it can keep; those count as analyses of ~0 ms), or
// MUMPS's.
DmumpsEntry realEntry() {
  static DmumpsEntry entry = [] {
    using ocelot::solvers::loadedLibrarySymbol;
    if (void* plugin = loadedLibrarySymbol("libocelot_ipopt", "dmumps_c"))
      return reinterpret_cast<DmumpsEntry>(plugin);
    void* next = dlsym(RTLD_NEXT, "dmumps_c");
    return reinterpret_cast<DmumpsEntry>(next ? next
                                              : loadedLibrarySymbol("libdmumps", "dmumps_c"));
  }();
  return entry;
}

// Writes the assembled symmetric matrix MUMPS is about to factorise.
void dump(const DMUMPS_STRUC_C& id, const char* path) {
  std::FILE* out = std::fopen(path, "w");
  if (!out) {
    std::fprintf(stderr, "mumps_counter: cannot write %s\n", path);
    return;
  }
  std::fprintf(out, "%%%%MatrixMarket matrix coordinate real symmetric\n%% icntl");
  for (int v : id.icntl) std::fprintf(out, " %d", v);
  std::fprintf(out, "\n%% cntl");
  for (double v : id.cntl) std::fprintf(out, " %.17g", v);
  std::fprintf(out, "\n%d %d %d\n", id.n, id.n, id.nz);
  for (int k = 0; k < id.nz; ++k) std::fprintf(out, "%d %d %.17g\n", id.irn[k], id.jcn[k], id.a[k]);
  std::fclose(out);
  std::fprintf(stderr, "mumps_counter: wrote factorisation %ld (n = %d, %d entries) to %s\n",
               g_factorisation.calls + 1, id.n, id.nz, path);
}

void report(const char* what, const JobStats& s) {
  if (s.calls == 0) return;
  std::fprintf(stderr, "mumps_counter: %ld %s, %.2f ms each, %.3f s in all\n", s.calls, what,
               1e3 * s.seconds / static_cast<double>(s.calls), s.seconds);
}

struct Reporter {
  ~Reporter() {
    report("analyses", g_analysis);
    report("factorisations", g_factorisation);
    report("solves", g_solve);
    report("other calls", g_other);
    if (g_factorisation.calls > 0) {
      std::fprintf(stderr, "mumps_counter: entries in the factors %ld to %ld (INFOG(29))\n",
                   g_min_entries, g_max_entries);
      std::fprintf(
          stderr, "mumps_counter: %.4g Mflop per factorisation (RINFOG(3)), %.3g Gflop/s\n",
          1e-6 * g_factorisation_flops / static_cast<double>(g_factorisation.calls),
          g_factorisation.seconds > 0.0 ? 1e-9 * g_factorisation_flops / g_factorisation.seconds
                                        : 0.0);
    }
  }
} g_reporter;

}  // namespace

extern "C" void dmumps_c(DMUMPS_STRUC_C* id) {
  const DmumpsEntry real = realEntry();
  if (!real) {
    std::fprintf(stderr, "mumps_counter: the MUMPS library is not loaded\n");
    return;
  }
  const int job = id->job;
  static const char* const dump_path = std::getenv("OCELOT_MUMPS_DUMP");
  static const long dump_at = [] {
    const char* at = std::getenv("OCELOT_MUMPS_DUMP_AT");
    return at ? std::atol(at) : 1L;
  }();
  if (job == 2 && dump_path && g_factorisation.calls + 1 == dump_at && id->irn && id->a)
    dump(*id, dump_path);
  const auto t0 = std::chrono::steady_clock::now();
  real(id);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  JobStats& s = job == 1 ? g_analysis : job == 2 ? g_factorisation : job == 3 ? g_solve : g_other;
  ++s.calls;
  s.seconds += dt;
  if (job == 2 && id->infog[0] >= 0) {
    // INFOG(29) < 0 means millions of entries.
    const long entries = id->infog[28] >= 0 ? id->infog[28] : -1000000L * id->infog[28];
    if (g_min_entries < 0 || entries < g_min_entries) g_min_entries = entries;
    if (entries > g_max_entries) g_max_entries = entries;
    g_factorisation_flops += id->rinfog[2];
  }
}
