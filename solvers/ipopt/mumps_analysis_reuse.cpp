#include "mumps_analysis_reuse.hpp"

#include <dlfcn.h>
#include <dmumps_c.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <vector>

#include "common/loaded_symbol.hpp"

namespace ocelot::ipopt {
namespace {

using DmumpsEntry = void (*)(DMUMPS_STRUC_C*);

// MUMPS's own dmumps_c: the next definition after this plugin, or, if the
// dynamic linker does not offer one to RTLD_NEXT, the loaded MUMPS library's.
DmumpsEntry realEntry() {
  static const DmumpsEntry entry = [] {
    void* next = dlsym(RTLD_NEXT, "dmumps_c");
    return reinterpret_cast<DmumpsEntry>(
        next ? next : solvers::loadedLibrarySymbol("libdmumps", "dmumps_c"));
  }();
  return entry;
}

constexpr int kAnalysis = 1, kInit = -1, kEnd = -2;

// What an analysis read and what it reported.
struct Analysis {
  const DMUMPS_STRUC_C* instance = nullptr;
  MUMPS_INT sym = 0, n = 0, nz = 0;
  MUMPS_INT8 nnz = 0;
  std::vector<MUMPS_INT> irn, jcn;
  std::array<MUMPS_INT, 60> icntl{};
  std::array<DMUMPS_REAL, 15> cntl{};
  std::array<MUMPS_INT, 80> info{}, infog{};
  std::array<DMUMPS_REAL, 40> rinfo{}, rinfog{};
};

size_t entries(const DMUMPS_STRUC_C& id) {
  const MUMPS_INT8 count = id.nnz > 0 ? id.nnz : id.nz;
  return count > 0 ? static_cast<size_t>(count) : 0;
}

// An analysis with these controls reads the pattern only: no maximum-transversal
// permutation (ICNTL(6)), no scaling computed during the analysis (ICNTL(8)
// -2 or 77), no ordering that uses the values (ICNTL(12) 2 or 3), no Schur
// complement (ICNTL(19)), centralised assembled input (ICNTL(5), ICNTL(18)).
bool readsPatternOnly(const DMUMPS_STRUC_C& id) {
  const auto icntl = [&](int k) { return id.icntl[k - 1]; };
  return icntl(5) == 0 && icntl(6) == 0 && icntl(8) != -2 && icntl(8) != 77 && icntl(12) <= 1 &&
         icntl(18) == 0 && icntl(19) == 0 && id.irn && id.jcn && entries(id) > 0;
}

bool repeats(const Analysis& a, const DMUMPS_STRUC_C& id) {
  const size_t count = entries(id);
  return a.instance == &id && a.sym == id.sym && a.n == id.n && a.nz == id.nz && a.nnz == id.nnz &&
         a.irn.size() == count && std::equal(a.icntl.begin(), a.icntl.end(), id.icntl) &&
         std::equal(a.cntl.begin(), a.cntl.end(), id.cntl) &&
         std::equal(a.irn.begin(), a.irn.end(), id.irn) &&
         std::equal(a.jcn.begin(), a.jcn.end(), id.jcn);
}

void record(Analysis& a, const DMUMPS_STRUC_C& id) {
  const size_t count = entries(id);
  a.instance = &id;
  a.sym = id.sym;
  a.n = id.n;
  a.nz = id.nz;
  a.nnz = id.nnz;
  a.irn.assign(id.irn, id.irn + count);
  a.jcn.assign(id.jcn, id.jcn + count);
  std::copy_n(id.icntl, a.icntl.size(), a.icntl.begin());
  std::copy_n(id.cntl, a.cntl.size(), a.cntl.begin());
  std::copy_n(id.info, a.info.size(), a.info.begin());
  std::copy_n(id.infog, a.infog.size(), a.infog.begin());
  std::copy_n(id.rinfo, a.rinfo.size(), a.rinfo.begin());
  std::copy_n(id.rinfog, a.rinfog.size(), a.rinfog.begin());
}

// The report of the analysis that still holds, as MUMPS gave it.
void restore(const Analysis& a, DMUMPS_STRUC_C& id) {
  std::copy(a.info.begin(), a.info.end(), id.info);
  std::copy(a.infog.begin(), a.infog.end(), id.infog);
  std::copy(a.rinfo.begin(), a.rinfo.end(), id.rinfo);
  std::copy(a.rinfog.begin(), a.rinfog.end(), id.rinfog);
}

// The last analysis of each live MUMPS instance (a few solvers per process).
std::mutex g_mutex;
std::vector<Analysis> g_analyses;
std::atomic<long> g_analysed{0}, g_reused{0};
thread_local long long g_mumps_nanoseconds = 0;  // per thread: solves may run side by side
thread_local long g_factorizations = 0;
thread_local long long g_factor_nanoseconds = 0;
thread_local double g_factor_flops = 0.0;
thread_local int g_reuse_scopes = 0;

void forget(const DMUMPS_STRUC_C* instance) {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (Analysis& a : g_analyses)
    if (a.instance == instance) a.instance = nullptr;
}

// True when `id` repeats its instance's last analysis; its report is then restored.
bool reuse(DMUMPS_STRUC_C& id) {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const Analysis& a : g_analyses)
    if (a.instance == &id && repeats(a, id)) {
      restore(a, id);
      return true;
    }
  return false;
}

void remember(const DMUMPS_STRUC_C& id) {
  std::lock_guard<std::mutex> lock(g_mutex);
  Analysis* slot = nullptr;
  for (Analysis& a : g_analyses)
    if (a.instance == &id || (!slot && !a.instance)) slot = &a;
  if (!slot) {
    constexpr size_t kInstances = 8;
    if (g_analyses.size() >= kInstances) g_analyses.erase(g_analyses.begin());
    slot = &g_analyses.emplace_back();
  }
  record(*slot, id);
}

}  // namespace

MumpsAnalysisReuse::MumpsAnalysisReuse(bool enabled) : enabled_(enabled) {
  if (enabled_) ++g_reuse_scopes;
}

MumpsAnalysisReuse::~MumpsAnalysisReuse() {
  if (enabled_) --g_reuse_scopes;
}

MumpsAnalysisCounts mumpsAnalysisCounts() {
  return {g_analysed.load(), g_reused.load()};
}

MumpsFactorizations mumpsFactorizations() {
  return {g_factorizations, 1e-9 * static_cast<double>(g_factor_nanoseconds), g_factor_flops};
}

double mumpsSeconds() {
  return 1e-9 * static_cast<double>(g_mumps_nanoseconds);
}

}  // namespace ocelot::ipopt

// For tests and diagnostics, which reach the plugin by dlsym.
extern "C" __attribute__((visibility("default"))) void ocelot_ipopt_mumps_analysis_counts(
    long* analysed, long* reused) {
  const ocelot::ipopt::MumpsAnalysisCounts counts = ocelot::ipopt::mumpsAnalysisCounts();
  *analysed = counts.analysed;
  *reused = counts.reused;
}

extern "C" __attribute__((visibility("default"))) double ocelot_ipopt_mumps_seconds() {
  return ocelot::ipopt::mumpsSeconds();
}

// Ipopt's calls into MUMPS land here (see the header).
extern "C" __attribute__((visibility("default"))) void dmumps_c(DMUMPS_STRUC_C* id) {
  using namespace ocelot::ipopt;
  const DmumpsEntry real = realEntry();
  if (!real) {
    std::fprintf(stderr, "ocelot ipopt plugin: the MUMPS library is not loaded\n");
    std::abort();
  }
  const int job = id->job;
  const bool analysis = job == kAnalysis && g_reuse_scopes > 0 && readsPatternOnly(*id);
  if (analysis && reuse(*id)) {
    ++g_reused;
    return;
  }
  if (job == kInit) forget(id);  // a new instance may sit where an old one was
  const auto t0 = std::chrono::steady_clock::now();
  real(id);
  const long long ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  g_mumps_nanoseconds += ns;
  if (job == 2 || job == 4 || job == 5 || job == 6) {  // each factorises
    ++g_factorizations;
    g_factor_nanoseconds += ns;
    if (id->info[0] >= 0) g_factor_flops += id->rinfog[2];  // RINFOG(3): elimination flops
  }
  if (job == kEnd) forget(id);
  if (job == kAnalysis || job == 4 || job == 6) {  // 4 and 6 analyse too
    ++g_analysed;
    if (analysis && id->info[0] >= 0)
      remember(*id);
    else
      forget(id);
  }
}
