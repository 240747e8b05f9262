#include "stage_layout.hpp"

#include <algorithm>

#include "ocelot/error.hpp"

namespace ocelot::riccati {
namespace {

constexpr const char* kNeeds =
    "riccati_ipm needs the NLP's stage structure (capability: stage_structure)";

[[noreturn]] void refuse(const std::string& why) {
  throw Error(std::string(kNeeds) + ": " + why);
}

}  // namespace

StageLayout::StageLayout(const SparseNlp& nlp) {
  const StageStructure* st = nlp.stageStructure();
  if (!st)
    throw Error(std::string(kNeeds) +
                ", which this NLP does not provide; use a transcription that exposes it "
                "(multiple_shooting) or another solver (ipopt)");
  const NlpStructure& s = nlp.structure();
  num_variables_ = s.num_variables;
  num_rows_ = s.num_constraints;
  if (st->knots.empty()) refuse("it has no knots");
  N = st->numKnots() - 1;
  if (static_cast<int>(st->intervals.size()) != N)
    refuse(std::to_string(st->knots.size()) + " knots but " + std::to_string(st->intervals.size()) +
           " intervals (expected one fewer)");
  nx = st->knots[0].state.size;
  nu = st->knots[0].control.size;
  np = static_cast<int>(st->parameters.size());

  // Variables: every one in exactly one knot block or the parameters.
  var_knot_.assign(num_variables_, -2);
  var_local_.assign(num_variables_, -1);
  knot_vars_.assign(static_cast<size_t>(numKnots()) * nz(), -1);
  const auto claim = [&](int v, int knot, int local) {
    if (v < 0 || v >= num_variables_)
      refuse("variable index " + std::to_string(v) + " is outside the NLP");
    if (var_knot_[v] != -2) refuse(nlp.variableName(v) + " belongs to two blocks");
    var_knot_[v] = knot;
    var_local_[v] = local;
  };
  for (int k = 0; k <= N; ++k) {
    const StageStructure::Knot& kn = st->knots[k];
    if (kn.state.size != nx || kn.control.size != nu)
      refuse("knot " + std::to_string(k) + " has " + std::to_string(kn.state.size) +
             " states and " + std::to_string(kn.control.size) + " controls, knot 0 " +
             std::to_string(nx) + " and " + std::to_string(nu) +
             " (the recursion needs the same sizes at every knot)");
    for (int i = 0; i < nx; ++i) {
      claim(kn.state.begin + i, k, i);
      knot_vars_[k * nz() + i] = kn.state.begin + i;
    }
    for (int i = 0; i < nu; ++i) {
      claim(kn.control.begin + i, k, nx + i);
      knot_vars_[k * nz() + nx + i] = kn.control.begin + i;
    }
  }
  parameters_ = st->parameters;
  for (int i = 0; i < np; ++i) claim(parameters_[i], -1, i);
  for (int v = 0; v < num_variables_; ++v)
    if (var_knot_[v] == -2) refuse(nlp.variableName(v) + " is in no knot and no parameter");

  // Rows.
  row_kind_.assign(num_rows_, RowKind::Path);
  row_stage_.assign(num_rows_, -1);
  row_local_.assign(num_rows_, -1);
  const auto claimRow = [&](int j, RowKind kind, int stage, int local) {
    if (j < 0 || j >= num_rows_) refuse("row index " + std::to_string(j) + " is outside the NLP");
    if (row_stage_[j] != -1) refuse(nlp.constraintName(j) + " belongs to two blocks");
    row_kind_[j] = kind;
    row_stage_[j] = stage;
    row_local_[j] = local;
  };
  initial_row_of_state_.assign(nx, -1);
  for (const auto& r : st->initial_state_rows) {
    if (var_knot_[r.variable] != 0 || var_local_[r.variable] >= nx)
      refuse("initial-state " + nlp.constraintName(r.row) + " fixes " +
             nlp.variableName(r.variable) + ", which is not a state of knot 0");
    claimRow(r.row, RowKind::Initial, 0, var_local_[r.variable]);
    initial_row_of_state_[var_local_[r.variable]] = r.row;
  }
  defect_first_row_.resize(N);
  for (int k = 0; k < N; ++k) {
    const IndexRange& d = st->intervals[k].defect_rows;
    if (d.size != nx)
      refuse("interval " + std::to_string(k) + " has " + std::to_string(d.size) +
             " defect rows for " + std::to_string(nx) + " states");
    defect_first_row_[k] = d.begin;
    for (int i = 0; i < nx; ++i) claimRow(d.begin + i, RowKind::Defect, k, i);
  }
  path_rows_.resize(numKnots());
  for (int k = 0; k <= N; ++k) {
    const IndexRange& p = st->knots[k].path_rows;
    for (int i = 0; i < p.size; ++i) {
      claimRow(p.begin + i, RowKind::Path, k, i);
      path_rows_[k].push_back(p.begin + i);
    }
  }
  for (int j = 0; j < num_rows_; ++j)
    if (row_stage_[j] == -1) refuse(nlp.constraintName(j) + " is in no block");

  // Block offsets.
  int off = 0;
  const auto take = [&](int size) {
    const int o = off;
    off += size;
    return o;
  };
  hk_.resize(numKnots());
  hp_.resize(numKnots());
  jp_.resize(numKnots());
  hc_.assign(N, 0);
  jd_.resize(N);
  hess_begin_ = off;
  for (int k = 0; k <= N; ++k) hk_[k] = take(nz() * nz());
  for (int k = 0; k <= N; ++k) hp_[k] = take(np * nz());
  hpp_ = take(np * np);
  // Cross blocks are allocated only if the pattern needs them (decided below).
  const int cross_at = off;
  hess_end_ = off;

  // Jacobian targets (relative offsets first, shifted once the sizes are known).
  jac_target_.assign(s.jac_rows.size(), -1);
  path_row_cols_.assign(num_rows_, {});
  std::vector<int> jac_kind(s.jac_rows.size());  // 0 defect, 1 path, 2 initial
  for (size_t e = 0; e < s.jac_rows.size(); ++e) {
    const int j = s.jac_rows[e], v = s.jac_cols[e];
    if (j < 0 || j >= num_rows_ || v < 0 || v >= num_variables_)
      refuse("Jacobian entry " + std::to_string(e) + " is outside the NLP");
    const int vk = var_knot_[v], vl = var_local_[v];
    const auto outside = [&](const std::string& what) {
      refuse("the Jacobian of " + nlp.constraintName(j) + " has an entry at " +
             nlp.variableName(v) + ", " + what);
    };
    switch (row_kind_[j]) {
      case RowKind::Initial:
        if (vk != 0 || vl != row_local_[j])
          outside("but an initial-state row reads only its state");
        jac_kind[e] = 2;
        break;
      case RowKind::Defect: {
        const int k = row_stage_[j];
        int col;
        if (vk == k)
          col = vl;
        else if (vk == k + 1)
          col = nz() + vl;
        else if (vk == -1)
          col = 2 * nz() + vl;
        else
          outside("but a defect of interval " + std::to_string(k) + " may read only knots " +
                  std::to_string(k) + " and " + std::to_string(k + 1) + " and the parameters");
        jac_target_[e] = row_local_[j] + col * nx;  // within defect block k
        jac_kind[e] = 0;
        break;
      }
      case RowKind::Path: {
        const int k = row_stage_[j];
        int col;
        if (vk == k)
          col = vl;
        else if (vk == -1)
          col = nz() + vl;
        else
          outside("but a path row of knot " + std::to_string(k) +
                  " may read only that knot and the parameters");
        jac_target_[e] = row_local_[j] + col * numPathRows(k);
        jac_kind[e] = 1;
        path_row_cols_[j].push_back(col);
        break;
      }
    }
  }
  for (auto& cols : path_row_cols_) {
    std::sort(cols.begin(), cols.end());
    cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
  }

  // Hessian targets.
  hess_target_.assign(s.hess_rows.size(), -1);
  hess_mirror_.assign(s.hess_rows.size(), -1);
  std::vector<char> is_cross(s.hess_rows.size(), 0);
  for (size_t e = 0; e < s.hess_rows.size(); ++e) {
    int a = s.hess_rows[e], b = s.hess_cols[e];
    if (a < 0 || a >= num_variables_ || b < 0 || b >= num_variables_)
      refuse("Hessian entry " + std::to_string(e) + " is outside the NLP");
    int ka = var_knot_[a], kb = var_knot_[b];
    // Order: parameters last; otherwise the later knot first.
    if (ka == -1 && kb != -1) {
      std::swap(a, b);
      std::swap(ka, kb);
    }
    if (kb != -1 && ka != -1 && kb > ka) {
      std::swap(a, b);
      std::swap(ka, kb);
    }
    const int la = var_local_[a], lb = var_local_[b];
    if (ka == -1 && kb == -1) {
      hess_target_[e] = hpp_ + la + lb * np;
      if (la != lb) hess_mirror_[e] = hpp_ + lb + la * np;
    } else if (kb == -1) {
      hess_target_[e] = hp_[ka] + lb + la * np;
    } else if (ka == kb) {
      hess_target_[e] = hk_[ka] + la + lb * nz();
      if (la != lb) hess_mirror_[e] = hk_[ka] + lb + la * nz();
    } else if (ka == kb + 1) {
      is_cross[e] = 1;
      cross_coupling = true;
      hess_target_[e] = la + lb * nz();  // within cross block kb
      hess_mirror_[e] = kb;              // its interval, until offsets are known
    } else {
      refuse("the Hessian of the Lagrangian couples " + nlp.variableName(a) + " and " +
             nlp.variableName(b) + ", knots " + std::to_string(ka) + " and " + std::to_string(kb) +
             ", which no defect joins");
    }
  }
  if (cross_coupling) {
    for (int k = 0; k < N; ++k) hc_[k] = take(nz() * nz());
    hess_end_ = off;
    for (size_t e = 0; e < s.hess_rows.size(); ++e)
      if (is_cross[e]) {
        hess_target_[e] += hc_[hess_mirror_[e]];
        hess_mirror_[e] = -1;
      }
  }
  (void)cross_at;
  jac_begin_ = off;
  for (int k = 0; k < N; ++k) jd_[k] = take(nx * (2 * nz() + np));
  for (int k = 0; k <= N; ++k) jp_[k] = take(numPathRows(k) * (nz() + np));
  jac_end_ = off;
  num_values_ = off;
  for (size_t e = 0; e < s.jac_rows.size(); ++e) {
    const int j = s.jac_rows[e];
    if (jac_kind[e] == 0)
      jac_target_[e] += jd_[row_stage_[j]];
    else if (jac_kind[e] == 1)
      jac_target_[e] += jp_[row_stage_[j]];
  }
}

void StageLayout::scatterJacobian(const double* jac_values, double* blocks) const {
  std::fill(blocks + jac_begin_, blocks + jac_end_, 0.0);
  for (size_t e = 0; e < jac_target_.size(); ++e)
    if (jac_target_[e] >= 0) blocks[jac_target_[e]] += jac_values[e];
}

void StageLayout::zeroHessian(double* blocks) const {
  std::fill(blocks + hess_begin_, blocks + hess_end_, 0.0);
}

void StageLayout::scatterHessian(const double* hess_values, double* blocks) const {
  std::fill(blocks + hess_begin_, blocks + hess_end_, 0.0);
  for (size_t e = 0; e < hess_target_.size(); ++e) {
    blocks[hess_target_[e]] += hess_values[e];
    if (hess_mirror_[e] >= 0) blocks[hess_mirror_[e]] += hess_values[e];
  }
}

}  // namespace ocelot::riccati
