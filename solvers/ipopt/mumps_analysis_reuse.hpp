#pragma once
// Keeps MUMPS's analysis (ordering and symbolic factorisation) between Ipopt
// solves of an NLP whose sparsity has not changed.
//
// Ipopt 3.11 re-runs MUMPS's analysis at the start of every solve, even when it
// re-optimises the same problem, and installs no headers for plugging in a
// linear solver of one's own. On the walking problem an analysis costs ~0.15 s,
// 13% of a receding-horizon iteration. This plugin therefore defines dmumps_c,
// which Ipopt's calls reach before MUMPS's (the plugin is loaded ahead of its
// dependencies), and forwards every call to MUMPS except an analysis that
// would repeat the previous one of the same MUMPS instance: same matrix
// pattern, same control parameters, and one that depends on the pattern only
// (no maximum-transversal permutation or scaling computed from the values).
// MUMPS documents that one analysis serves any number of factorisations of
// matrices with that pattern. The steps stay as good, but not bit-identical:
// SCOTCH orders the same pattern slightly differently at each analysis (its
// random state moves on; predicted flops within +-4% on the walking problem),
// and a kept analysis keeps its ordering.
namespace ocelot::ipopt {

// While alive, the calling thread's repeated analyses are skipped; with
// `enabled` false (or outside any scope) every call is forwarded.
class MumpsAnalysisReuse {
 public:
  explicit MumpsAnalysisReuse(bool enabled);
  ~MumpsAnalysisReuse();
  MumpsAnalysisReuse(const MumpsAnalysisReuse&) = delete;
  MumpsAnalysisReuse& operator=(const MumpsAnalysisReuse&) = delete;

 private:
  bool enabled_;
};

struct MumpsAnalysisCounts {
  long analysed = 0;  // analyses MUMPS ran
  long reused = 0;    // analyses skipped because the previous one still held
};

// Process-wide counts since the plugin was loaded. Both stay 0 when Ipopt's
// calls bypass this plugin (e.g. a program that links MUMPS itself ahead of
// it): then nothing is reused, and nothing else changes.
MumpsAnalysisCounts mumpsAnalysisCounts();

// Wall time the calling thread spent inside MUMPS (every call that reached it
// through this plugin) since the plugin was loaded, in seconds; 0 when the
// calls bypass it. Per thread, because solves on other threads may run meanwhile.
// Ipopt 3.11's own linear-algebra timer misses its restoration phase, which
// runs on another IpoptData; this clock does not.
double mumpsSeconds();

// The calling thread's MUMPS factorisations (jobs 2, 4, 5, 6) since the plugin
// was loaded: their count, wall time and elimination flops (RINFOG(3)).
struct MumpsFactorizations {
  long count = 0;
  double seconds = 0.0;
  double flops = 0.0;
};
MumpsFactorizations mumpsFactorizations();

}  // namespace ocelot::ipopt
