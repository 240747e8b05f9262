// The core's composition of every plugin's dynamics terms into one xdot = f(z).
#include "ocelot/composite_dynamics.hpp"

#include <algorithm>
#include <map>

#include "ocelot/error.hpp"

namespace ocelot {

BoundFunction BoundFunction::bind(KnotFunctionPtr function, const VariableLayout& layout,
                                  const std::string& owner) {
  BoundFunction b;
  b.function = function;
  b.owner = owner;
  for (const auto& in : function->inputs()) {
    const VariableInfo& v = layout.get(in.variable, owner);
    if (in.size != v.spec.size)
      throw ConfigError("plugin '" + owner + "', function '" + function->name() + "': input '" +
                        in.variable + "' has size " + std::to_string(in.size) +
                        " but the variable has size " + std::to_string(v.spec.size));
    const auto cols = columnNames(v.spec);
    for (int i = 0; i < v.spec.size; ++i) {
      b.input_index.push_back(v.offset + i);
      b.input_names.push_back(cols[i]);
    }
  }
  const int n = b.inputSize();
  const Sparsity& J = function->jacobianSparsity();
  for (int k = 0; k < J.nnz(); ++k)
    if (J.rows[k] < 0 || J.rows[k] >= function->outputSize() || J.cols[k] < 0 || J.cols[k] >= n)
      throw Error("plugin '" + owner + "', function '" + function->name() +
                  "': Jacobian pattern entry out of range");
  const Sparsity& H = function->hessianSparsity();
  for (int k = 0; k < H.nnz(); ++k)
    if (H.cols[k] < 0 || H.rows[k] >= n || H.cols[k] > H.rows[k])
      throw Error("plugin '" + owner + "', function '" + function->name() +
                  "': Hessian pattern entry not in the lower triangle");
  return b;
}

CompositeDynamics::CompositeDynamics(const VariableLayout& layout,
                                     const std::vector<Owned<DynamicsTerm>>& terms)
    : layout_(layout) {
  const int nx = layout.numStates();
  std::vector<std::string> row_owner(nx);
  row_names_.resize(nx);
  for (const auto& owned : terms) {
    Term t;
    t.bound = BoundFunction::bind(owned.term.function, layout, owned.owner);
    for (const auto& s : owned.term.states) {
      const VariableInfo& v = layout.get(s, owned.owner);
      if (v.spec.kind != VariableKind::State)
        throw ConfigError("plugin '" + owned.owner + "' gives dynamics to '" + s +
                          "', which is a " + variableKindName(v.spec.kind) + ", not a state");
      const auto cols = columnNames(v.spec);
      for (int i = 0; i < v.spec.size; ++i) {
        const int row = v.offset + i;
        if (!row_owner[row].empty())
          throw ConfigError("state '" + s + "' gets dynamics from two plugins: '" + row_owner[row] +
                            "' and '" + owned.owner + "'");
        row_owner[row] = owned.owner;
        row_names_[row] = "plugin '" + owned.owner + "', state " + cols[i];
        t.rows.push_back(row);
      }
    }
    if (static_cast<int>(t.rows.size()) != owned.term.function->outputSize())
      throw ConfigError("plugin '" + owned.owner + "': dynamics function '" +
                        owned.term.function->name() + "' has " +
                        std::to_string(owned.term.function->outputSize()) + " outputs for " +
                        std::to_string(t.rows.size()) + " state components");
    terms_.push_back(std::move(t));
  }
  for (const auto& v : layout.variables())
    if (v.spec.kind == VariableKind::State && row_owner[v.offset].empty())
      throw ConfigError("state '" + v.spec.name + "' (declared by '" + v.spec.owner +
                        "') has no dynamics: no plugin gives its time derivative");

  // Jacobian: rows are disjoint between terms, so entries concatenate.
  for (auto& t : terms_) {
    const Sparsity& J = t.bound.function->jacobianSparsity();
    t.jac_offset = jac_.nnz();
    for (int k = 0; k < J.nnz(); ++k) jac_.add(t.rows[J.rows[k]], t.bound.input_index[J.cols[k]]);
  }
  // Hessian: terms may overlap; merge into one lower-triangular pattern.
  std::map<std::pair<int, int>, int> index;
  for (auto& t : terms_) {
    const Sparsity& H = t.bound.function->hessianSparsity();
    for (int k = 0; k < H.nnz(); ++k) {
      int r = t.bound.input_index[H.rows[k]], c = t.bound.input_index[H.cols[k]];
      if (c > r) std::swap(r, c);
      auto [it, inserted] = index.emplace(std::make_pair(r, c), static_cast<int>(index.size()));
      t.hes_map.push_back(it->second);
    }
  }
  hes_.rows.resize(index.size());
  hes_.cols.resize(index.size());
  for (const auto& [rc, k] : index) {
    hes_.rows[k] = rc.first;
    hes_.cols[k] = rc.second;
  }
}

namespace {
struct CompositeData : DynamicsData {
  std::vector<BoundFunctionData> terms;
};
}  // namespace

std::unique_ptr<DynamicsData> CompositeDynamics::createData() const {
  auto d = std::make_unique<CompositeData>();
  d->terms.reserve(terms_.size());
  for (const auto& t : terms_) d->terms.emplace_back(t.bound);
  return d;
}

void CompositeDynamics::evaluate(const double* z, const KnotContext& ctx, DynamicsData& data,
                                 double* xdot) const {
  auto& d = static_cast<CompositeData&>(data);
  for (size_t i = 0; i < terms_.size(); ++i) {
    const Term& t = terms_[i];
    BoundFunctionData& td = d.terms[i];
    t.bound.gather(z, td.z.data());
    t.bound.function->evaluate(td.z.data(), ctx, td.data.get(), td.out.data());
    for (size_t r = 0; r < t.rows.size(); ++r) xdot[t.rows[r]] = td.out[r];
  }
}

void CompositeDynamics::jacobian(const double* z, const KnotContext& ctx, DynamicsData& data,
                                 double* values) const {
  auto& d = static_cast<CompositeData&>(data);
  for (size_t i = 0; i < terms_.size(); ++i) {
    const Term& t = terms_[i];
    BoundFunctionData& td = d.terms[i];
    t.bound.gather(z, td.z.data());
    t.bound.function->jacobian(td.z.data(), ctx, td.data.get(), values + t.jac_offset);
  }
}

void CompositeDynamics::hessian(const double* z, const KnotContext& ctx, DynamicsData& data,
                                const double* weights, double* values) const {
  auto& d = static_cast<CompositeData&>(data);
  std::fill(values, values + hes_.nnz(), 0.0);
  for (size_t i = 0; i < terms_.size(); ++i) {
    const Term& t = terms_[i];
    BoundFunctionData& td = d.terms[i];
    if (t.hes_map.empty()) continue;
    t.bound.gather(z, td.z.data());
    for (size_t r = 0; r < t.rows.size(); ++r) td.weights[r] = weights[t.rows[r]];
    t.bound.function->hessian(td.z.data(), ctx, td.data.get(), td.weights.data(), td.hes.data());
    for (size_t k = 0; k < t.hes_map.size(); ++k) values[t.hes_map[k]] += td.hes[k];
  }
}

std::string CompositeDynamics::rowName(int row) const {
  return row_names_.at(row);
}

}  // namespace ocelot
