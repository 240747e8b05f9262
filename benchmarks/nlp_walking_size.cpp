// Cost of one NLP evaluation and of one Ipopt iteration for a synthetic banded
// problem of the walking planner's size (21 knots x (88 states + 80 controls)
// = 3,528 variables), and allocations inside the NLP callbacks.
// Prints medians over repetitions; timings are wall clock on this machine.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "ocelot/config.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

const char* kConfig = R"(
horizon: {intervals: 20, dt: 0.1}
dynamics: [{plugin: synthetic_banded, chunks: 11, constraint_rows: 4}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt, options: {tol: 1.0e-8}}
)";

template <class F>
double medianSeconds(F&& f, int reps) {
  std::vector<double> t(reps);
  for (int i = 0; i < reps; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
  }
  std::sort(t.begin(), t.end());
  return t[reps / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const bool eval_only = argc > 1 && std::string(argv[1]) == "--eval-only";
  ocelot::PluginRegistry registry;
  registry.loadAll();
  ocelot::Config config = ocelot::parseConfig(kConfig, "benchmark", ".");
  // Further arguments are config overrides, e.g. solver.options.mumps_pivot_order=5.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).find('=') != std::string::npos) ocelot::applyOverride(config, argv[i]);
  ocelot::Setup setup = ocelot::buildSetup(config, registry);
  auto nlp = setup.transcription->transcribe(setup.problem);
  const auto& s = nlp->structure();
  std::printf(
      "synthetic walking-size NLP: %d variables, %d constraints, %zu Jacobian and %zu Hessian "
      "nonzeros\n",
      s.num_variables, s.num_constraints, s.jac_rows.size(), s.hess_rows.size());
  std::vector<double> x(s.num_variables), g(s.num_constraints), jac(s.jac_rows.size()),
      hes(s.hess_rows.size()), lambda(s.num_constraints, 0.3), grad(s.num_variables);
  nlp->initialGuess(x.data());
  double f = 0;
  const int reps = 51;
  const double t_f = medianSeconds(
      [&] {
        nlp->objective(x.data(), f);
        nlp->gradient(x.data(), grad.data());
      },
      reps);
  const double t_g = medianSeconds([&] { nlp->constraints(x.data(), g.data()); }, reps);
  const double t_j = medianSeconds([&] { nlp->jacobian(x.data(), jac.data()); }, reps);
  const double t_h =
      medianSeconds([&] { nlp->hessian(x.data(), 1.0, lambda.data(), hes.data()); }, reps);
  g_allocations = 0;
  g_counting = true;
  nlp->objective(x.data(), f);
  nlp->gradient(x.data(), grad.data());
  nlp->constraints(x.data(), g.data());
  nlp->jacobian(x.data(), jac.data());
  nlp->hessian(x.data(), 1.0, lambda.data(), hes.data());
  g_counting = false;
  const long callback_allocations = g_allocations.load();
  std::printf(
      "median per evaluation: objective+gradient %.3f ms, constraints %.3f ms, Jacobian %.3f ms, "
      "Hessian %.3f ms\n",
      1e3 * t_f, 1e3 * t_g, 1e3 * t_j, 1e3 * t_h);
  std::printf("allocations in one round of all NLP callbacks: %ld\n", callback_allocations);

  if (eval_only) return callback_allocations == 0 ? 0 : 1;
  // Ipopt: time per iteration, and the share spent in our callbacks.
  std::vector<double> per_iter, eval_share;
  int iterations = 0;
  for (int r = 0; r < 5; ++r) {
    ocelot::SolveResult res = setup.solver->solve(*nlp, nullptr);
    iterations = res.iterations;
    per_iter.push_back(res.solve_time_s / std::max(1, res.iterations));
    eval_share.push_back(res.eval_time_s / std::max(1e-12, res.solve_time_s));
  }
  std::sort(per_iter.begin(), per_iter.end());
  std::sort(eval_share.begin(), eval_share.end());
  std::printf(
      "Ipopt (MUMPS): %d iterations, median %.2f ms per iteration, of which %.0f%% in NLP "
      "evaluations\n",
      iterations, 1e3 * per_iter[2], 100 * eval_share[2]);
  std::printf("ratio Hessian / constraints evaluation: %.1f\n", t_h / t_g);
  return callback_allocations == 0 ? 0 : 1;
}
