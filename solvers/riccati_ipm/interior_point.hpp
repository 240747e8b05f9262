#pragma once
// A primal-dual interior-point method for stage-structured NLPs, after
// Wachter and Biegler's Ipopt (Math. Prog. 106, 2006): a barrier on the bounds
// and slacks, a filter line search with second-order corrections, inertia
// correction by a primal regularisation, and each Newton step from the
// Riccati recursion of riccati_kkt.hpp instead of a sparse LDL'.
//
// Path rows may be elastic (L1-softened: c - s + t_l - t_u = 0 with t >= 0 at
// a cost `elastic_penalty` (t_l + t_u)), so that every subproblem has a
// feasible point and every iteration a plan; defects and the initial state stay
// hard. Rows still violated at the end are reported in SolveResult::softened_rows.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/solver.hpp"

namespace ocelot::riccati {

struct IpmOptions {
  // Termination (as Ipopt's: the scaled NLP error, then each unscaled part).
  int max_iterations = 3000;
  double tol = 1e-8;
  double constr_viol_tol = 1e-4;
  double dual_inf_tol = 1.0;
  double compl_inf_tol = 1e-4;
  double acceptable_tol = 1e-6;
  int acceptable_iter = 15;
  double acceptable_constr_viol_tol = 1e-2;
  double acceptable_dual_inf_tol = 1e10;
  double acceptable_compl_inf_tol = 1e-2;
  // Barrier. adaptive: Mehrotra's probing picks mu at each iteration, and the
  // monotone (Fiacco-McCormick) rule takes over while a filter of objective
  // and violation sees no progress (Nocedal, Waechter and Waltz 2009, as Ipopt's
  // mu_strategy adaptive); monotone: the monotone rule only, from mu_init.
  bool adaptive_mu = false;
  double mu_max_factor = 1000.0;  // mu <= this times the start's complementarity
  double adaptive_mu_monotone_init_factor = 0.8;
  double sigma_max = 100.0;
  double mu_init = 0.1;
  double mu_min = 1e-11;
  double mu_linear_decrease = 0.2;    // kappa_mu
  double mu_superlinear_power = 1.5;  // theta_mu
  double barrier_tol_factor = 10.0;   // kappa_eps
  double tau_min = 0.99;
  // Start.
  double bound_push = 1e-2;
  double bound_frac = 1e-2;
  double bound_relax_factor = 1e-8;
  double bound_mult_init = 1.0;  // bound multipliers of a cold start; a warm start's floor
  // A cold start's constraint multipliers: least squares (Ipopt's), kept when
  // their largest is at most constr_mult_init_max; else zero.
  bool least_square_init_multipliers = true;
  double constr_mult_init_max = 1000.0;
  // Elastic rows.
  bool elastic_inequalities = true;
  bool elastic_equalities = false;
  double elastic_penalty = 1e4;
  // Linear algebra.
  double equality_regularization = 1e-8;  // delta_c of hard path equalities
  int max_refinement_steps = 10;
  double refinement_tol = 1e-10;  // residual ratio at which refinement stops
  // A step whose residual ratio stays above this is treated as singular: the
  // regularisation grows and the system is factorised again.
  double residual_ratio_singular = 1e-5;
  // Inertia correction: knot (regularise only the knots whose reduced Hessian
  // is not positive definite, redoing just those) or global (Ipopt's delta_w I
  // on the whole Hessian, refactorising everything).
  enum class InertiaCorrection { Knot, Global } inertia_correction = InertiaCorrection::Global;
  double first_hessian_perturbation = 1e-4;
  double perturbation_decrease = 1.0 / 3.0;  // of the last perturbation, per iteration
  bool carry_perturbation = true;
  double min_hessian_perturbation = 1e-20;
  double max_hessian_perturbation = 1e40;
  // Line search.
  int max_soc = 4;
  int max_restoration_iterations = 50;
  // Scaling: objective and rows scaled down so no gradient exceeds this at the
  // start, then the objective times obj_scaling_factor.
  double nlp_scaling_max_gradient = 100.0;
  double obj_scaling_factor = 1.0;
  // The step of the constraint multipliers: the primal step, the full step, or
  // the one that minimises the dual infeasibility.
  enum class AlphaForY { Primal, Full, MinDualInfeasibility } alpha_for_y = AlphaForY::Primal;
  // Real-time iterations, for solves started from multipliers (receding
  // horizon): rti_linearizations linearisations, each followed by at most
  // rti_qp_iterations interior-point iterations on its quadratic model, then
  // chord steps of a forward simulation until the dynamics and the initial
  // state hold to rti_dynamics_tol (at most rti_projection_sweeps).
  bool real_time_iterations = false;
  int rti_linearizations = 1;
  int rti_qp_iterations = 10;
  int rti_projection_sweeps = 5;
  double rti_dynamics_tol = 1e-8;
  double rti_mu_init = 0.1;  // the centred start's complementarity
  // Parallelism and output.
  int threads = 1;
  int print_level = 0;  // 0 silent, 1 a line per iteration
};

// Statistics of one solve beyond SolveResult.
struct IpmStatistics {
  int factorizations = 0;
  int refinement_steps = 0;
  double factor_flops = 0.0;
};

class InteriorPoint {
 public:
  InteriorPoint();
  ~InteriorPoint();
  // A start with multipliers is a warm start (its duals are used). Never throws
  // for the NLP's faults: they end the solve with a status and a message.
  SolveResult solve(SparseNlp& nlp, const PrimalDual* start, const IpmOptions& options,
                    const std::atomic<bool>& stop);
  const IpmStatistics& statistics() const { return stats_; }

 private:
  class Run;
  IpmStatistics stats_;
  // Kept across solves of the same NLP structure (MPC): the layout, the KKT
  // solver and every buffer, so that a warm solve does not allocate.
  std::unique_ptr<Run> run_;
};

}  // namespace ocelot::riccati
