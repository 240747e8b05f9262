// Time per interval of defect, defectJacobian and defectHessian for every
// integrator on sparse systems of the walking problem's size (nx = 87, nu = 78):
// the chain test system and one with the walking problem's structure.
// Not a test: run bench_integrators [nx nu np [integrator]].
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <random>

#include "integrator_support.hpp"
#include "mock_dynamics.hpp"

namespace {
template <class F>
double microseconds(F&& f) {
  using clock = std::chrono::steady_clock;
  int reps = 1;
  for (;;) {
    const auto t0 = clock::now();
    for (int i = 0; i < reps; ++i) f();
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    if (s > 0.3 || reps >= (1 << 20)) return 1e6 * s / reps;
    reps *= 2;
  }
}

void run(const std::string& label, const ocelot::ContinuousDynamics& dyn, const std::string& only) {
  using namespace ocelot;
  using namespace ocelot::test;
  const VariableLayout& vl = dyn.layout();
  std::cout << "\n"
            << label << " dynamics: nx = " << vl.numStates() << ", nu = " << vl.numControls()
            << ", np = " << vl.numParameters() << ", f_z nonzeros " << dyn.jacobianSparsity().nnz()
            << ", f'' nonzeros " << dyn.hessianSparsity().nnz() << "\n";
  std::cout << std::left << std::setw(34) << "integrator" << std::right << std::setw(10)
            << "jac nnz" << std::setw(10) << "hes nnz" << std::setw(14) << "defect [us]"
            << std::setw(14) << "jacobian [us]" << std::setw(14) << "hessian [us]"
            << "\n";
  for (const std::string& name : integratorNames()) {
    if (!only.empty() && name != only) continue;
    for (const std::string& params :
         name == "cvodes"
             ? std::vector<std::string>{"{linear_solver: dense}", "{linear_solver: sparse}"}
             : std::vector<std::string>{"{}"}) {
      auto integ = makeIntegrator(name, params);
      integ->setup(dyn);
      auto data = integ->createData();
      const IntervalLayout& L = integ->intervalLayout();
      std::mt19937_64 rng(1);
      const std::vector<double> w = randomInterval(L, rng);
      const IntervalContext ctx = intervalContext(0.0, w[L.h()]);
      std::vector<double> d(L.nx), jac(integ->defectJacobianSparsity().nnz()),
          hes(integ->defectHessianSparsity().nnz()), lambda(L.nx, 0.3);
      const double td = microseconds([&] { integ->defect(w.data(), ctx, *data, d.data()); });
      const double tj =
          microseconds([&] { integ->defectJacobian(w.data(), ctx, *data, jac.data()); });
      const double th = integ->providesExactHessian() ? microseconds([&] {
        integ->defectHessian(w.data(), ctx, *data, lambda.data(), hes.data());
      })
                                                      : 0.0;
      std::cout << std::left << std::setw(34) << (name + " " + (name == "cvodes" ? params : ""))
                << std::right << std::setw(10) << jac.size() << std::setw(10) << hes.size()
                << std::fixed << std::setprecision(1) << std::setw(14) << td << std::setw(14) << tj
                << std::setw(14);
      if (integ->providesExactHessian())
        std::cout << th;
      else
        std::cout << "-";
      std::cout << "\n";
    }
  }
}
}  // namespace

int main(int argc, char** argv) {
  using namespace ocelot;
  using namespace ocelot::test;
  const int nx = argc > 1 ? std::atoi(argv[1]) : 87;
  const int nu = argc > 2 ? std::atoi(argv[2]) : 78;
  const int np = argc > 3 ? std::atoi(argv[3]) : 2;
  const std::string only = argc > 4 ? argv[4] : "";
  const ChainDynamics chain(nx, nu, np);
  run("chain", chain, only);
  if (nx == 87 && nu == 78) run("walking_like", *walkingLike(), only);
  return 0;
}
