#include "stage_integrator.hpp"

#include <algorithm>
#include <cassert>
#include <utility>

#include "ocelot/error.hpp"

namespace ocelot::integrators {

double StageScheme::coupling(int j, int l) const {
  if (j < 0 || j >= static_cast<int>(a.size()) || l < 0 || l >= static_cast<int>(a[j].size()))
    return 0.0;
  return a[j][l];
}

StageScheme thetaScheme(std::string name, double theta) {
  StageScheme s;
  s.name = std::move(name);
  s.c = {0.0, 1.0};
  s.from_x1 = {false, true};
  s.b = {1.0 - theta, theta};
  return s;
}

void StageScheme::validate() const {
  const auto n = c.size();
  if (n == 0) throw Error("integrator '" + name + "': a scheme needs at least one stage");
  if (from_x1.size() != n || b.size() != n)
    throw Error("integrator '" + name + "': " + std::to_string(n) + " stage times but " +
                std::to_string(from_x1.size()) + " stage bases and " + std::to_string(b.size()) +
                " weights; expected the same number");
  if (a.size() > n)
    throw Error("integrator '" + name + "': coupling rows for " + std::to_string(a.size()) +
                " stages, expected at most " + std::to_string(n));
  for (size_t j = 0; j < a.size(); ++j)
    if (a[j].size() > j)
      throw Error("integrator '" + name + "': stage " + std::to_string(j) + " couples to " +
                  std::to_string(a[j].size()) + " stages; an explicit stage reads only the " +
                  std::to_string(j) + " before it");
}

// Workspaces of one interval evaluation; sized once, reused by every call.
class StageIntegrator::Data final : public IntegratorData {
 public:
  std::vector<std::unique_ptr<DynamicsData>> dyn;  // one per stage
  std::vector<KnotContext> ctx;                    // per stage
  std::vector<double> y;                           // stage inputs, stages x nz
  std::vector<double> k;                           // stage values, stages x nx
  std::vector<std::vector<double>> f, yv, kv;      // f_z, Y and K values per stage
  std::vector<double> hes, t;                      // f'' weighted, T (shared by stages)
  std::vector<double> sigma;                       // adjoints / h, stages x nx
  std::vector<double> mu, nu;                      // nx
  std::vector<double> acc;                         // dense accumulator (nw), zero between uses
  std::vector<double> rvec;                        // the h row, nw, zero between uses
  std::vector<double> scratch;                     // dynamics' coordinate-order values
};

StageIntegrator::StageIntegrator(StageScheme scheme) : scheme_(std::move(scheme)) {
  scheme_.validate();
}

void StageIntegrator::setup(const ContinuousDynamics& dynamics) {
  view_.setup(dynamics, scheme_.name);
  interval_ = intervalLayoutOf(view_);
  const IntervalLayout& L = interval_;
  const int nx = L.nx, nu = L.nu, np = L.np, nz = view_.nz(), nw = L.size(), hcol = L.h();
  const int s = scheme_.stages();

  stages_.assign(s, Stage{});
  for (int j = 0; j < s; ++j) {
    Stage& st = stages_[j];
    const double c = scheme_.c[j];
    const int base = scheme_.from_x1[j] ? L.x1() : L.x0();
    std::vector<Entry> e;
    for (int r = 0; r < nx; ++r) e.emplace_back(r, base + r, 1.0);
    bool coupled = false;
    for (int l = 0; l < j; ++l) {
      if (scheme_.coupling(j, l) == 0.0) continue;
      coupled = true;
      const SparsePattern& kl = stages_[l].k;
      for (int q = 0; q < kl.outerSize(); ++q)
        for (SparsePattern::InnerIterator it(kl, q); it; ++it) e.emplace_back(q, it.col(), 1.0);
    }
    if (coupled)
      for (int r = 0; r < nx; ++r) e.emplace_back(r, hcol, 1.0);
    for (int i = 0; i < nu; ++i) {
      if (c != 1.0) e.emplace_back(nx + i, L.u0() + i, 1.0);
      if (c != 0.0) e.emplace_back(nx + i, L.u1() + i, 1.0);
    }
    for (int i = 0; i < np; ++i) e.emplace_back(nx + nu + i, L.p() + i, 1.0);
    st.y = patternFromEntries(nz, nw, e);

    st.y0.assign(st.y.nonZeros(), 0.0);
    for (int r = 0; r < nx; ++r) st.y0[findEntry(st.y, r, base + r)] += 1.0;
    for (int i = 0; i < nu; ++i) {
      if (c != 1.0) st.y0[findEntry(st.y, nx + i, L.u0() + i)] += 1.0 - c;
      if (c != 0.0) st.y0[findEntry(st.y, nx + i, L.u1() + i)] += c;
    }
    for (int i = 0; i < np; ++i) st.y0[findEntry(st.y, nx + nu + i, L.p() + i)] += 1.0;
    st.y_h.clear();
    if (coupled)
      for (int r = 0; r < nx; ++r) st.y_h.push_back(findEntry(st.y, r, hcol));
    st.couplings.clear();
    for (int l = 0; l < j; ++l) {
      const double a = scheme_.coupling(j, l);
      if (a == 0.0) continue;
      st.couplings.push_back({l, a, entryPositions(stages_[l].k, st.y)});
    }

    st.k = structuralProduct(view_.jacobian(), st.y);
    st.yt = transposeWithSource(st.y, st.yt_src);
    st.t = structuralProduct(view_.hessian(), st.y);
    st.r = lowerTriangle(structuralProduct(st.yt, st.t));
  }

  // Defect Jacobian: identities at x0 and x1, the h column, every weighted K_j.
  std::vector<Entry> e;
  for (int r = 0; r < nx; ++r) {
    e.emplace_back(r, L.x0() + r, 1.0);
    e.emplace_back(r, L.x1() + r, 1.0);
    e.emplace_back(r, hcol, 1.0);
  }
  for (int j = 0; j < s; ++j) {
    if (scheme_.b[j] == 0.0) continue;
    const SparsePattern& kj = stages_[j].k;
    for (int q = 0; q < kj.outerSize(); ++q)
      for (SparsePattern::InnerIterator it(kj, q); it; ++it) e.emplace_back(q, it.col(), 1.0);
  }
  d_ = patternFromEntries(nx, nw, e);
  d0_.assign(d_.nonZeros(), 0.0);
  d_h_.resize(nx);
  for (int r = 0; r < nx; ++r) {
    d0_[findEntry(d_, r, L.x0() + r)] -= 1.0;
    d0_[findEntry(d_, r, L.x1() + r)] += 1.0;
    d_h_[r] = findEntry(d_, r, hcol);
  }
  for (int j = 0; j < s; ++j) {
    Stage& st = stages_[j];
    st.k_to_d = scheme_.b[j] == 0.0 ? std::vector<int>{} : entryPositions(st.k, d_);
  }

  // Defect Hessian: every stage's lower(Y^T T), and the h row of the products h k_j.
  e.clear();
  for (int j = 0; j < s; ++j) {
    const Stage& st = stages_[j];
    for (int q = 0; q < st.r.outerSize(); ++q)
      for (SparsePattern::InnerIterator it(st.r, q); it; ++it) e.emplace_back(q, it.col(), 1.0);
    for (int q = 0; q < st.k.outerSize(); ++q)
      for (SparsePattern::InnerIterator it(st.k, q); it; ++it) e.emplace_back(hcol, it.col(), 1.0);
  }
  hes_ = patternFromEntries(nw, nw, e);
  for (Stage& st : stages_) st.r_to_hes = entryPositions(st.r, hes_);
  hes_hrow_.resize(nw);
  for (int col = 0; col < nw; ++col) hes_hrow_[col] = findEntry(hes_, hcol, col);

  jac_sparsity_ = toSparsity(d_);
  hes_sparsity_ = toSparsity(hes_);
  ready_ = true;
}

void StageIntegrator::checkSetup(const char* call) const {
  if (!ready_)
    throw Error("integrator '" + scheme_.name + "': " + call + "() called before setup(dynamics)");
}

StageIntegrator::Data& StageIntegrator::dataOf(IntegratorData& data) const {
  assert(dynamic_cast<Data*>(&data) != nullptr && "IntegratorData from another integrator");
  return static_cast<Data&>(data);
}

std::unique_ptr<IntegratorData> StageIntegrator::createData() const {
  checkSetup("createData");
  const int s = scheme_.stages(), nx = interval_.nx, nz = view_.nz(), nw = interval_.size();
  auto data = std::make_unique<Data>();
  for (int j = 0; j < s; ++j) data->dyn.push_back(view_.dynamics().createData());
  data->ctx.resize(s);
  data->y.assign(static_cast<size_t>(s) * nz, 0.0);
  data->k.assign(static_cast<size_t>(s) * nx, 0.0);
  size_t t_size = 0;
  for (int j = 0; j < s; ++j) {
    const Stage& st = stages_[j];
    data->f.emplace_back(view_.jacobian().nonZeros(), 0.0);
    data->yv.emplace_back(st.y0);
    data->kv.emplace_back(st.k.nonZeros(), 0.0);
    t_size = std::max(t_size, static_cast<size_t>(st.t.nonZeros()));
  }
  data->hes.assign(view_.hessian().nonZeros(), 0.0);
  data->t.assign(t_size, 0.0);
  data->sigma.assign(static_cast<size_t>(s) * nx, 0.0);
  data->mu.assign(nx, 0.0);
  data->nu.assign(nx, 0.0);
  data->acc.assign(nw, 0.0);
  data->rvec.assign(nw, 0.0);
  data->scratch.assign(view_.scratchSize(), 0.0);
  return data;
}

void StageIntegrator::forward(const double* w, const IntervalContext& ctx, Data& data,
                              bool derivatives) const {
  const IntervalLayout& L = interval_;
  const int nx = L.nx, nu = L.nu, np = L.np, nz = view_.nz();
  const double h = w[L.h()];
  for (int j = 0; j < scheme_.stages(); ++j) {
    const Stage& st = stages_[j];
    const double c = scheme_.c[j];
    double* y = data.y.data() + static_cast<size_t>(j) * nz;
    double* k = data.k.data() + static_cast<size_t>(j) * nx;
    const double* base = w + (scheme_.from_x1[j] ? L.x1() : L.x0());
    std::copy(base, base + nx, y);
    for (const Stage::Coupling& cp : st.couplings) {
      const double* kl = data.k.data() + static_cast<size_t>(cp.from) * nx;
      for (int r = 0; r < nx; ++r) y[r] += h * cp.a * kl[r];
    }
    for (int i = 0; i < nu; ++i) y[nx + i] = (1.0 - c) * w[L.u0() + i] + c * w[L.u1() + i];
    std::copy(w + L.p(), w + L.p() + np, y + nx + nu);
    data.ctx[j] = stageContext(ctx, c, h, scheme_.from_x1[j]);
    view_.dynamics().evaluate(y, data.ctx[j], *data.dyn[j], k);
    if (!derivatives) continue;

    view_.evalJacobian(y, data.ctx[j], *data.dyn[j], data.scratch.data(), data.f[j].data());
    std::vector<double>& yv = data.yv[j];
    std::copy(st.y0.begin(), st.y0.end(), yv.begin());
    for (const Stage::Coupling& cp : st.couplings) {
      const std::vector<double>& kv = data.kv[cp.from];
      const double* kl = data.k.data() + static_cast<size_t>(cp.from) * nx;
      const double ha = h * cp.a;
      for (size_t q = 0; q < cp.k_to_y.size(); ++q) yv[cp.k_to_y[q]] += ha * kv[q];
      for (int r = 0; r < nx; ++r) yv[st.y_h[r]] += cp.a * kl[r];
    }
    multiplyFixed(view_.jacobian(), data.f[j].data(), st.y, yv.data(), st.k, data.kv[j].data(),
                  data.acc.data());
  }
}

void StageIntegrator::defect(const double* w, const IntervalContext& ctx, IntegratorData& data,
                             double* d) const {
  checkSetup("defect");
  Data& dt = dataOf(data);
  forward(w, ctx, dt, false);
  const IntervalLayout& L = interval_;
  const int nx = L.nx;
  const double h = w[L.h()];
  for (int r = 0; r < nx; ++r) d[r] = w[L.x1() + r] - w[L.x0() + r];
  for (int j = 0; j < scheme_.stages(); ++j) {
    const double hb = h * scheme_.b[j];
    if (hb == 0.0) continue;
    const double* k = dt.k.data() + static_cast<size_t>(j) * nx;
    for (int r = 0; r < nx; ++r) d[r] -= hb * k[r];
  }
}

void StageIntegrator::defectJacobian(const double* w, const IntervalContext& ctx,
                                     IntegratorData& data, double* values) const {
  checkSetup("defectJacobian");
  Data& dt = dataOf(data);
  forward(w, ctx, dt, true);
  const int nx = interval_.nx;
  const double h = w[interval_.h()];
  std::copy(d0_.begin(), d0_.end(), values);
  for (int j = 0; j < scheme_.stages(); ++j) {
    const double b = scheme_.b[j];
    if (b == 0.0) continue;
    const std::vector<int>& to_d = stages_[j].k_to_d;
    const std::vector<double>& kv = dt.kv[j];
    for (size_t q = 0; q < to_d.size(); ++q) values[to_d[q]] -= h * b * kv[q];
    const double* k = dt.k.data() + static_cast<size_t>(j) * nx;
    for (int r = 0; r < nx; ++r) values[d_h_[r]] -= b * k[r];
  }
}

void StageIntegrator::defectHessian(const double* w, const IntervalContext& ctx,
                                    IntegratorData& data, const double* weights,
                                    double* values) const {
  checkSetup("defectHessian");
  Data& dt = dataOf(data);
  forward(w, ctx, dt, true);
  const IntervalLayout& L = interval_;
  const int nx = L.nx, nz = view_.nz(), nw = L.size(), hcol = L.h();
  const int s = scheme_.stages();
  const double h = w[hcol];
  std::fill(values, values + hes_.nonZeros(), 0.0);
  for (int j = 0; j < s; ++j) {
    double* sigma = dt.sigma.data() + static_cast<size_t>(j) * nx;
    for (int r = 0; r < nx; ++r) sigma[r] = -scheme_.b[j] * weights[r];
  }

  double* acc = dt.acc.data();
  const SparsePattern& fz = view_.jacobian();
  for (int j = s - 1; j >= 0; --j) {
    const Stage& st = stages_[j];
    const double* sigma = dt.sigma.data() + static_cast<size_t>(j) * nx;
    for (int r = 0; r < nx; ++r) dt.mu[r] = h * sigma[r];

    // Y^T (mu . f''(y_j)) Y, lower triangle, accumulated row by row.
    const double* y = dt.y.data() + static_cast<size_t>(j) * nz;
    view_.evalHessian(y, dt.ctx[j], *dt.dyn[j], dt.mu.data(), dt.scratch.data(), dt.hes.data());
    const std::vector<double>& yv = dt.yv[j];
    multiplyFixed(view_.hessian(), dt.hes.data(), st.y, yv.data(), st.t, dt.t.data(), acc);
    const int* ytp = st.yt.outerIndexPtr();
    const int* yti = st.yt.innerIndexPtr();
    const int* tp = st.t.outerIndexPtr();
    const int* ti = st.t.innerIndexPtr();
    const int* rp = st.r.outerIndexPtr();
    const int* ri = st.r.innerIndexPtr();
    for (int a = 0; a < nw; ++a) {
      if (rp[a] == rp[a + 1]) continue;
      for (int q = ytp[a]; q < ytp[a + 1]; ++q) {
        const double ya = yv[st.yt_src[q]];
        const int m = yti[q];
        for (int kt = tp[m]; kt < tp[m + 1] && ti[kt] <= a; ++kt) acc[ti[kt]] += ya * dt.t[kt];
      }
      for (int kr = rp[a]; kr < rp[a + 1]; ++kr) {
        values[st.r_to_hes[kr]] += acc[ri[kr]];
        acc[ri[kr]] = 0.0;
      }
    }

    // Propagate to the stages this one reads: sigma_l += a_jl f_x(y_j)^T mu_j.
    if (st.couplings.empty()) continue;
    std::fill(dt.nu.begin(), dt.nu.end(), 0.0);
    const std::vector<double>& f = dt.f[j];
    for (int r = 0; r < nx; ++r)
      for (int kf = fz.outerIndexPtr()[r]; kf < fz.outerIndexPtr()[r + 1]; ++kf) {
        const int col = fz.innerIndexPtr()[kf];
        if (col < nx) dt.nu[col] += f[kf] * dt.mu[r];
      }
    for (const Stage::Coupling& cp : st.couplings) {
      double* sl = dt.sigma.data() + static_cast<size_t>(cp.from) * nx;
      for (int r = 0; r < nx; ++r) sl[r] += cp.a * dt.nu[r];
    }
  }

  // The bilinear products h k_j: r = sum_j K_j^T sigma_j in the h row.
  double* rvec = dt.rvec.data();
  for (int j = 0; j < s; ++j) {
    const SparsePattern& kp = stages_[j].k;
    const double* sigma = dt.sigma.data() + static_cast<size_t>(j) * nx;
    const std::vector<double>& kv = dt.kv[j];
    for (int q = 0; q < nx; ++q)
      for (int kk = kp.outerIndexPtr()[q]; kk < kp.outerIndexPtr()[q + 1]; ++kk)
        rvec[kp.innerIndexPtr()[kk]] += sigma[q] * kv[kk];
  }
  for (int col = 0; col < nw; ++col) {
    if (rvec[col] == 0.0) continue;
    assert(hes_hrow_[col] >= 0);
    values[hes_hrow_[col]] += col == hcol ? 2.0 * rvec[col] : rvec[col];
    rvec[col] = 0.0;
  }
}

}  // namespace ocelot::integrators
