#include "ocp/transcription.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace bodytwin::ocp {
namespace {

/// Value and Jacobian (dim × w.size(), row-major) of f(w) by chunked forward AD.
template <typename F>
void jet_jacobian(const std::vector<double>& w, int dim, F&& f, double* val, std::vector<double>& J) {
  const int nd = static_cast<int>(w.size());
  std::vector<Jet> wj(nd), out(dim);
  J.assign(static_cast<size_t>(dim) * nd, 0.0);
  for (int c0 = 0; c0 < nd; c0 += kJetSize) {
    for (int i = 0; i < nd; ++i) {
      wj[i] = Jet(w[i]);
      if (i >= c0 && i < c0 + kJetSize) wj[i].v[i - c0] = 1.0;
    }
    f(wj.data(), out.data());
    const int nc = std::min(kJetSize, nd - c0);
    for (int r = 0; r < dim; ++r)
      for (int d = 0; d < nc; ++d) J[static_cast<size_t>(r) * nd + c0 + d] = out[r].v[d];
  }
  for (int r = 0; r < dim; ++r) val[r] = out[r].a;
}

std::string component(const std::string& name, int i, int dim) {
  return dim > 1 ? name + "[" + std::to_string(i) + "]" : name;
}

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

}  // namespace

namespace {
/// "stage 'bend'" (or its index when unnamed), for variable and constraint names.
std::string stage_name(const Problem& pb, int s) {
  return "stage '" + (pb.stages[s].name.empty() ? std::to_string(s) : pb.stages[s].name) + "'";
}
}  // namespace

Transcription::Transcription(const Problem& pb, const IntegratorOptions& integ)
    : pb_(pb), integ_(integ), nx_(pb.nx()), nu_(pb.nu()), np_(pb.np()), zero_(std::max(pb.nu(), 1), 0.0) {
  layout_variables();
  add_constraint_blocks();
  build_gauss_newton_pattern();
  collect_elements();
  build_exact_hessian_pattern();
}

void Transcription::layout_variables() {
  const Problem& pb = pb_;
  const int S = static_cast<int>(pb.stages.size());
  const bool pwl = pb.controls == ControlInterpolation::PiecewiseLinear;
  auto stage_label = [&](int s) { return stage_name(pb, s); };
  int off = 0;
  for (int s = 0; s < S; ++s) {
    x0_.push_back(off);
    for (int k = 0; k <= pb.stages[s].intervals; ++k)
      for (int i = 0; i < nx_; ++i)
        var_names_.push_back("state '" + pb.state_names[i] + "' at " + stage_label(s) + " node " + std::to_string(k));
    off += (pb.stages[s].intervals + 1) * nx_;
  }
  unode_.resize(S);
  for (int s = 0; s < S; ++s) {
    const int N = pb.stages[s].intervals;
    for (int k = 0; k < (pwl ? N + 1 : N); ++k) {
      if (pwl && k == 0 && s > 0 && pb.stages[s].continue_controls) {
        unode_[s].push_back(unode_[s - 1].back());
        continue;
      }
      unode_[s].push_back(off);
      for (int i = 0; i < nu_; ++i)
        var_names_.push_back("control '" + pb.control_names[i] + "' at " + stage_label(s) +
                             (pwl ? " node " : " interval ") + std::to_string(k));
      off += nu_;
    }
  }
  p0_ = off;
  for (int i = 0; i < np_; ++i) var_names_.push_back("parameter '" + pb.parameter_names[i] + "'");
  off += np_;
  for (int s = 0; s < S; ++s) {
    T_.push_back(pb.stages[s].free_duration ? off++ : -1);
    if (T_.back() >= 0) var_names_.push_back("duration of " + stage_label(s));
  }
  n_ = off;
}

void Transcription::add_constraint_blocks() {
  const Problem& pb = pb_;
  const int S = static_cast<int>(pb.stages.size());
  const bool pwl = pb.controls == ControlInterpolation::PiecewiseLinear;
  auto stage_label = [&](int s) { return stage_name(pb, s); };
  // Constraint blocks, in the documented row order.
  int row = 0, nnz = 0;
  auto add = [&](Block b, const std::string& what, const std::vector<std::string>& comp) {
    b.row0 = row;
    b.jac0 = nnz;
    row += b.dim;
    nnz += b.dim * static_cast<int>(b.cols.size() + b.diag.size());
    for (int i = 0; i < b.dim; ++i) con_names_.push_back(comp.empty() ? component(what, i, b.dim) : comp[i] + what);
    blocks_.push_back(std::move(b));
  };
  for (int s = 0; s < S; ++s) {
    for (int k = 0; k < pb.stages[s].intervals; ++k) {
      Block b{Kind::Continuity, s, k, 0};
      b.dim = nx_;
      const int ua = unode_[s][k], ub = pwl ? unode_[s][k + 1] : -1;
      for (int i = 0; i < nx_; ++i) b.cols.push_back(x_index(s, k) + i);
      for (int i = 0; i < nu_; ++i) b.cols.push_back(ua + i);
      if (pwl)
        for (int i = 0; i < nu_; ++i) b.cols.push_back(ub + i);
      for (int i = 0; i < np_; ++i) b.cols.push_back(p0_ + i);
      if (T_[s] >= 0) b.cols.push_back(T_[s]);
      b.diag.push_back({x_index(s, k + 1), -1.0});
      std::vector<std::string> comp;
      for (int i = 0; i < nx_; ++i) comp.push_back("continuity of '" + pb.state_names[i] + "'");
      add(std::move(b), " on " + stage_label(s) + " interval " + std::to_string(k), comp);
    }
  }
  for (int s = 0; s + 1 < S; ++s) {
    Block b{Kind::Transition, s, pb.stages[s].intervals, 0};
    b.dim = nx_;
    if (!pb.stages[s].transition.empty())
      b.cols = node_cols(s, b.node);
    else
      b.diag.push_back({x_index(s, -1), -1.0});
    b.diag.push_back({x_index(s + 1, 0), 1.0});
    std::vector<std::string> comp;
    for (int i = 0; i < nx_; ++i) comp.push_back("transition of '" + pb.state_names[i] + "'");
    add(std::move(b), " from " + stage_label(s) + " to " + stage_label(s + 1), comp);
  }
  for (int s = 0; s < S; ++s) {
    const auto& path = pb.stages[s].path;
    for (int c = 0; c < static_cast<int>(path.size()); ++c)
      for (int k = path[c].at_first_node ? 0 : 1; k <= pb.stages[s].intervals; ++k) {
        Block b{Kind::Path, s, k, c};
        b.dim = path[c].g.dim();
        b.cols = node_cols(s, k);
        std::vector<std::string> comp;
        for (int i = 0; i < b.dim; ++i) comp.push_back("path '" + component(path[c].name, i, b.dim) + "'");
        add(std::move(b), " at " + stage_label(s) + " node " + std::to_string(k), comp);
      }
  }
  for (int c = 0; c < static_cast<int>(pb.point_constraints.size()); ++c) {
    const auto& pc = pb.point_constraints[c];
    const int node = pc.node < 0 ? pb.stages[pc.stage].intervals : pc.node;
    Block b{Kind::Point, pc.stage, node, c};
    b.dim = pc.g.dim();
    b.cols = node_cols(pc.stage, node);
    add(std::move(b), "point '" + pc.name + "'", {});
  }
  for (int c = 0; c < static_cast<int>(pb.link_constraints.size()); ++c) {
    const auto& lc = pb.link_constraints[c];
    Block b{Kind::Link, lc.stage_a, 0, c};
    b.dim = lc.g.dim();
    for (int i = 0; i < nx_; ++i) b.cols.push_back(x_index(lc.stage_a, lc.node_a) + i);
    for (int i = 0; i < nx_; ++i) b.cols.push_back(x_index(lc.stage_b, lc.node_b) + i);
    for (int i = 0; i < np_; ++i) b.cols.push_back(p0_ + i);
    add(std::move(b), "link '" + lc.name + "'", {});
  }
  m_ = row;
  nnz_jac_ = nnz;
}

void Transcription::build_gauss_newton_pattern() {
  const Problem& pb = pb_;
  const int S = static_cast<int>(pb.stages.size());
  // Union of the residual blocks' cols × cols.
  std::map<std::pair<int, int>, int> entry;
  for (int s = 0; s < S; ++s) {
    if (pb.stages[s].residual.empty()) continue;
    for (int k = 0; k <= pb.stages[s].intervals; ++k) {
      Residual r{s, k, node_cols(s, k), {}};
      const int nc = static_cast<int>(r.cols.size());
      r.hess.assign(static_cast<size_t>(nc) * nc, -1);
      for (int a = 0; a < nc; ++a)
        for (int b = 0; b < nc; ++b) {
          if (r.cols[a] < r.cols[b]) continue;
          auto it = entry.emplace(std::make_pair(r.cols[a], r.cols[b]), static_cast<int>(hess_entries_.size()));
          if (it.second) hess_entries_.push_back(it.first->first);
          r.hess[a * nc + b] = it.first->second;
        }
      residuals_.push_back(std::move(r));
    }
  }
}

void Transcription::collect_elements() {
  const Problem& pb = pb_;
  const int S = static_cast<int>(pb.stages.size());
  block_element_.assign(blocks_.size(), -1);
  auto objective_share = [this](Element& e) {
    e.objective0 = element_objective_size_;
    element_objective_size_ += static_cast<int>(e.cols.size());
  };
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (blocks_[i].cols.empty()) continue;
    block_element_[i] = static_cast<int>(elements_.size());
    elements_.push_back({static_cast<int>(i), blocks_[i].cols, -1, -1, {}});
    const Block& b = blocks_[i];
    if (b.kind == Kind::Continuity && !pb.stages[b.stage].lagrange.empty()) objective_share(elements_.back());
  }
  for (int s = 0; s < S; ++s) {
    if (pb.stages[s].mayer.empty()) continue;
    elements_.push_back({-1, node_cols(s, pb.stages[s].intervals), s, -1, {}});
    objective_share(elements_.back());
  }
  for (size_t i = 0; i < residuals_.size(); ++i) {
    elements_.push_back({-1, residuals_[i].cols, -1, static_cast<int>(i), {}});
    objective_share(elements_.back());
  }
}

Transcription::ElementFirstOrder Transcription::element_first_order(int e) const {
  const Element& el = elements_[e];
  ElementFirstOrder d;
  d.objective0 = el.objective0;
  if (el.block >= 0) {
    const Block& b = blocks_[el.block];
    d.jac0 = b.jac0;
    d.row0 = b.row0;
    d.rows = b.dim;
  }
  return d;
}

int Transcription::x_index(int s, int k) const {
  if (k < 0) k = pb_.stages[s].intervals;
  return x0_[s] + k * nx_;
}

int Transcription::u_index(int s, int k) const {
  if (k < 0) k = pb_.stages[s].intervals;
  const auto& un = unode_[s];
  return un[std::min<int>(k, static_cast<int>(un.size()) - 1)];
}

double Transcription::duration(const double* z, int s) const { return T_[s] >= 0 ? z[T_[s]] : pb_.stages[s].duration; }

double Transcription::dt_dT(int s, int k) const { return double(k) / pb_.stages[s].intervals; }

std::vector<int> Transcription::node_cols(int s, int k) const {
  std::vector<int> c;
  for (int i = 0; i < nx_; ++i) c.push_back(x_index(s, k) + i);
  for (int i = 0; i < nu_; ++i) c.push_back(u_index(s, k) + i);
  for (int i = 0; i < np_; ++i) c.push_back(p0_ + i);
  if (T_[s] >= 0) c.push_back(T_[s]);
  return c;
}

void Transcription::node_eval(const NodeFunction& fn, const double* z, int s, int k, double* val,
                              std::vector<double>* jac) const {
  const double t = duration(z, s) * dt_dT(s, k);
  const double* x = z + x_index(s, k);
  const double* u = nu_ ? z + u_index(s, k) : zero_.data();
  const double* p = np_ ? z + p0_ : nullptr;
  if (!jac) {
    fn(t, x, u, p, val);
    return;
  }
  std::vector<double> w(x, x + nx_);
  w.insert(w.end(), u, u + nu_);
  if (np_) w.insert(w.end(), p, p + np_);
  w.push_back(t);
  const int nxu = nx_ + nu_, nd = nxu + np_ + 1, dim = fn.dim();
  std::vector<double> J;
  jet_jacobian(
      w, dim, [&](const Jet* wj, Jet* out) { fn(wj[nd - 1], wj, wj + nx_, np_ ? wj + nxu : nullptr, out); }, val, J);
  // Columns [x | u | p | t] -> node_cols [x | u | p | T] with dt/dT = k/N.
  const bool freeT = T_[s] >= 0;
  const int nc = nd - 1 + (freeT ? 1 : 0);
  jac->assign(static_cast<size_t>(dim) * nc, 0.0);
  for (int r = 0; r < dim; ++r) {
    for (int c = 0; c < nd - 1; ++c) (*jac)[r * nc + c] = J[r * nd + c];
    if (freeT) (*jac)[r * nc + nc - 1] = J[r * nd + nd - 1] * dt_dT(s, k);
  }
}

IntegratorOptions Transcription::stage_integrator(int s) const {
  IntegratorOptions o = integ_;
  if (pb_.stages[s].stiff && o.method != IntegratorMethod::RKF45) o.method = IntegratorMethod::SDIRK2;
  return o;
}

IntervalSpec Transcription::interval_spec(int s, int k) const {
  const Stage& st = pb_.stages[s];
  IntervalSpec spec;
  spec.dynamics = &st.dynamics;
  spec.lagrange = st.lagrange.empty() ? nullptr : &st.lagrange;
  spec.piecewise_linear = pb_.controls == ControlInterpolation::PiecewiseLinear;
  spec.nx = nx_;
  spec.nu = nu_;
  spec.np = np_;
  spec.interval = k;
  spec.intervals = st.intervals;
  return spec;
}

void Transcription::interval_inputs(const double* z, int s, int k, const double*& x0, const double*& ua,
                                    const double*& ub) const {
  const bool pwl = pb_.controls == ControlInterpolation::PiecewiseLinear;
  x0 = z + x_index(s, k);
  ua = nu_ ? z + unode_[s][k] : zero_.data();
  ub = nu_ ? (pwl ? z + unode_[s][k + 1] : ua) : zero_.data();
}

bool Transcription::eval_link(const Block& b, const double* z, double* val, std::vector<double>* jac) const {
  const auto& lc = pb_.link_constraints[b.item];
  const double* xa = z + x_index(lc.stage_a, lc.node_a);
  const double* xb = z + x_index(lc.stage_b, lc.node_b);
  const double* p = np_ ? z + p0_ : nullptr;
  if (!jac) {
    lc.g(xa, xb, p, val);
    return all_finite(val, b.dim);
  }
  std::vector<double> w(xa, xa + nx_);
  w.insert(w.end(), xb, xb + nx_);
  if (np_) w.insert(w.end(), p, p + np_);
  jet_jacobian(
      w, b.dim, [&](const Jet* wj, Jet* out) { lc.g(wj, wj + nx_, np_ ? wj + 2 * nx_ : nullptr, out); }, val, *jac);
  return all_finite(val, b.dim);
}

bool Transcription::eval(const double* z, double& f, double* g) {
  f = 0;
  std::vector<double> val(std::max(nx_, 1)), x1(nx_);
  for (const Block& b : blocks_) {
    double* gb = g + b.row0;
    const Stage& st = pb_.stages[b.stage];
    switch (b.kind) {
      case Kind::Continuity: {
        const double *x0, *ua, *ub;
        interval_inputs(z, b.stage, b.node, x0, ua, ub);
        double q = 0;
        if (!integrate_interval<double>(interval_spec(b.stage, b.node), stage_integrator(b.stage), x0, ua, ub,
                                        np_ ? z + p0_ : nullptr, duration(z, b.stage), x1.data(), q))
          return false;
        const double* xn = z + x_index(b.stage, b.node + 1);
        for (int i = 0; i < nx_; ++i) gb[i] = x1[i] - xn[i];
        f += q;
        break;
      }
      case Kind::Transition: {
        const double* next = z + x_index(b.stage + 1, 0);
        if (st.transition.empty()) {
          const double* end = z + x_index(b.stage, -1);
          for (int i = 0; i < nx_; ++i) gb[i] = next[i] - end[i];
        } else {
          node_eval(st.transition, z, b.stage, b.node, val.data(), nullptr);
          for (int i = 0; i < nx_; ++i) gb[i] = next[i] - val[i];
        }
        break;
      }
      case Kind::Path:
        node_eval(st.path[b.item].g, z, b.stage, b.node, gb, nullptr);
        break;
      case Kind::Point:
        node_eval(pb_.point_constraints[b.item].g, z, b.stage, b.node, gb, nullptr);
        break;
      case Kind::Link:
        if (!eval_link(b, z, gb, nullptr)) return false;
        break;
    }
  }
  for (int s = 0; s < static_cast<int>(pb_.stages.size()); ++s) {
    const Stage& st = pb_.stages[s];
    if (!st.mayer.empty()) {
      double m = 0;
      node_eval(st.mayer, z, s, st.intervals, &m, nullptr);
      f += m;
    }
  }
  for (const Residual& r : residuals_) {
    const NodeFunction& fn = pb_.stages[r.stage].residual;
    val.resize(fn.dim());
    node_eval(fn, z, r.stage, r.node, val.data(), nullptr);
    for (double v : val) f += 0.5 * v * v;
  }
  return std::isfinite(f) && all_finite(g, m_);
}

bool Transcription::eval_derivatives(const double* z, double* grad, double* jac, double* element_objective) {
  std::fill(grad, grad + n_, 0.0);
  std::vector<double> val(std::max(nx_, 1)), J;
  IntervalResult ir;
  // An element's own share of grad f, when asked for.
  double sink = 0;
  auto share = [&](int element, int c) -> double* {
    const int o = element < 0 || !element_objective ? -1 : elements_[element].objective0;
    return o < 0 ? &sink : element_objective + o + c;
  };
  int mayer_element = 0, residual_element = 0;
  for (const Element& el : elements_) mayer_element += el.block >= 0 ? 1 : 0;
  for (size_t bi = 0; bi < blocks_.size(); ++bi) {
    const Block& b = blocks_[bi];
    double* jb = jac + b.jac0;
    const Stage& st = pb_.stages[b.stage];
    const size_t dense = static_cast<size_t>(b.dim) * b.cols.size();
    switch (b.kind) {
      case Kind::Continuity: {
        const double *x0, *ua, *ub;
        interval_inputs(z, b.stage, b.node, x0, ua, ub);
        if (!integrate_with_sensitivities(interval_spec(b.stage, b.node), stage_integrator(b.stage), x0, ua, ub,
                                          np_ ? z + p0_ : nullptr, duration(z, b.stage), T_[b.stage] >= 0, ir))
          return false;
        std::copy(ir.dx1.begin(), ir.dx1.end(), jb);
        if (!st.lagrange.empty())
          for (size_t c = 0; c < b.cols.size(); ++c) {
            grad[b.cols[c]] += ir.dq[c];
            *share(block_element_[bi], static_cast<int>(c)) = ir.dq[c];
          }
        break;
      }
      case Kind::Transition:
        if (!st.transition.empty()) {
          node_eval(st.transition, z, b.stage, b.node, val.data(), &J);
          for (size_t i = 0; i < dense; ++i) jb[i] = -J[i];
        }
        break;
      case Kind::Path:
      case Kind::Point: {
        const NodeFunction& fn = b.kind == Kind::Path ? st.path[b.item].g : pb_.point_constraints[b.item].g;
        val.resize(b.dim);
        node_eval(fn, z, b.stage, b.node, val.data(), &J);
        std::copy(J.begin(), J.end(), jb);
        break;
      }
      case Kind::Link:
        val.resize(b.dim);
        if (!eval_link(b, z, val.data(), &J)) return false;
        std::copy(J.begin(), J.end(), jb);
        break;
    }
    double* jd = jb + dense;
    for (const auto& d : b.diag)
      for (int r = 0; r < b.dim; ++r) *jd++ = d.second;
  }
  for (int s = 0; s < static_cast<int>(pb_.stages.size()); ++s) {
    const Stage& st = pb_.stages[s];
    if (st.mayer.empty()) continue;
    const std::vector<int> cols = node_cols(s, st.intervals);
    double m = 0;
    node_eval(st.mayer, z, s, st.intervals, &m, &J);
    for (size_t c = 0; c < cols.size(); ++c) {
      grad[cols[c]] += J[c];
      *share(mayer_element, static_cast<int>(c)) = J[c];
    }
    ++mayer_element;
  }
  residual_element = mayer_element;
  for (const Residual& r : residuals_) {
    const NodeFunction& fn = pb_.stages[r.stage].residual;
    const int dim = fn.dim(), nc = static_cast<int>(r.cols.size());
    val.resize(dim);
    node_eval(fn, z, r.stage, r.node, val.data(), &J);
    for (int c = 0; c < nc; ++c) {  // gradient of 1/2 |r|^2: J^T r
      double g = 0;
      for (int i = 0; i < dim; ++i) g += val[i] * J[i * nc + c];
      grad[r.cols[c]] += g;
      *share(residual_element, c) = g;
    }
    ++residual_element;
  }
  return all_finite(grad, n_) && all_finite(jac, nnz_jac_);
}

void Transcription::jacobian_structure(int* rows, int* cols) const {
  for (const Block& b : blocks_) {
    int e = b.jac0;
    for (int r = 0; r < b.dim; ++r)
      for (int c : b.cols) {
        rows[e] = b.row0 + r;
        cols[e++] = c;
      }
    for (const auto& d : b.diag)
      for (int r = 0; r < b.dim; ++r) {
        rows[e] = b.row0 + r;
        cols[e++] = d.first + r;
      }
  }
}

void Transcription::hessian_structure(int* rows, int* cols) const {
  for (size_t e = 0; e < hess_entries_.size(); ++e) {
    rows[e] = hess_entries_[e].first;
    cols[e] = hess_entries_[e].second;
  }
}

bool Transcription::eval_gauss_newton(const double* z, double factor, double* values) {
  std::fill(values, values + hess_entries_.size(), 0.0);
  std::vector<double> val, J;
  for (const Residual& r : residuals_) {
    const NodeFunction& fn = pb_.stages[r.stage].residual;
    const int dim = fn.dim(), nc = static_cast<int>(r.cols.size());
    val.resize(dim);
    node_eval(fn, z, r.stage, r.node, val.data(), &J);
    for (int a = 0; a < nc; ++a)
      for (int b = 0; b < nc; ++b) {
        const int h = r.hess[a * nc + b];
        if (h < 0) continue;
        double acc = 0;
        for (int i = 0; i < dim; ++i) acc += J[i * nc + a] * J[i * nc + b];
        values[h] += factor * acc;
      }
  }
  return all_finite(values, nnz_hessian());
}

std::vector<double> Transcription::control_at(const double* z, int s, int k) const {
  if (!nu_) return {};
  const double* u = z + u_index(s, k);
  return std::vector<double>(u, u + nu_);
}

}  // namespace bodytwin::ocp

namespace bodytwin::ocp {

void Transcription::bounds(std::vector<double>& zl, std::vector<double>& zu, std::vector<double>& gl,
                           std::vector<double>& gu) const {
  zl.assign(n_, -kInf);
  zu.assign(n_, kInf);
  auto tighten = [&](int i0, int n, const std::vector<double>& lo, const std::vector<double>& hi) {
    for (int i = 0; i < n; ++i) {
      if (!lo.empty()) zl[i0 + i] = std::max(zl[i0 + i], lo[i]);
      if (!hi.empty()) zu[i0 + i] = std::min(zu[i0 + i], hi[i]);
    }
  };
  for (int s = 0; s < static_cast<int>(pb_.stages.size()); ++s) {
    const Stage& st = pb_.stages[s];
    for (int k = 0; k <= st.intervals; ++k) tighten(x_index(s, k), nx_, st.x_lower, st.x_upper);
    for (int u : unode_[s]) tighten(u, nu_, st.u_lower, st.u_upper);
    if (T_[s] >= 0) tighten(T_[s], 1, {st.duration_min}, {st.duration_max});
  }
  for (const NodeBounds& nb : pb_.node_bounds) tighten(x_index(nb.stage, nb.node), nx_, nb.lower, nb.upper);
  tighten(p0_, np_, pb_.p_lower, pb_.p_upper);

  gl.assign(m_, 0.0);
  gu.assign(m_, 0.0);
  for (const Block& b : blocks_) {
    const std::vector<double>* lo = nullptr;
    const std::vector<double>* hi = nullptr;
    if (b.kind == Kind::Path) {
      lo = &pb_.stages[b.stage].path[b.item].lower;
      hi = &pb_.stages[b.stage].path[b.item].upper;
    } else if (b.kind == Kind::Point) {
      lo = &pb_.point_constraints[b.item].lower;
      hi = &pb_.point_constraints[b.item].upper;
    } else if (b.kind == Kind::Link) {
      lo = &pb_.link_constraints[b.item].lower;
      hi = &pb_.link_constraints[b.item].upper;
    }
    if (!lo) continue;
    for (int i = 0; i < b.dim; ++i) {
      gl[b.row0 + i] = (*lo)[i];
      gu[b.row0 + i] = (*hi)[i];
    }
  }
}

void Transcription::scaling(std::vector<double>& zf, std::vector<double>& gf) const {
  zf.assign(n_, 1.0);
  gf.assign(m_, 1.0);
  auto inv = [](const std::vector<double>& scale, int i) { return scale.empty() ? 1.0 : 1.0 / scale[i]; };
  for (int s = 0; s < static_cast<int>(pb_.stages.size()); ++s) {
    for (int k = 0; k <= pb_.stages[s].intervals; ++k)
      for (int i = 0; i < nx_; ++i) zf[x_index(s, k) + i] = inv(pb_.state_scale, i);
    for (int u : unode_[s])
      for (int i = 0; i < nu_; ++i) zf[u + i] = inv(pb_.control_scale, i);
  }
  for (int i = 0; i < np_; ++i) zf[p0_ + i] = inv(pb_.parameter_scale, i);
  for (const Block& b : blocks_) {
    const std::vector<double>* scale = nullptr;
    if (b.kind == Kind::Continuity || b.kind == Kind::Transition)
      scale = &pb_.state_scale;
    else if (b.kind == Kind::Path)
      scale = &pb_.stages[b.stage].path[b.item].scale;
    else if (b.kind == Kind::Point)
      scale = &pb_.point_constraints[b.item].scale;
    else
      scale = &pb_.link_constraints[b.item].scale;
    for (int i = 0; i < b.dim; ++i) gf[b.row0 + i] = inv(*scale, i);
  }
}

}  // namespace bodytwin::ocp
