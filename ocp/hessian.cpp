// Exact Hessian of the Lagrangian of the multiple-shooting NLP by second-order
// forward AD (Jet2), element by element (see Transcription::element_count).
#include <algorithm>
#include <cmath>
#include <map>

#include "ocp/transcription.hpp"

namespace bodytwin::ocp {
namespace {

/// H (n × n, row-major) = Σ_r weights[r] ∇² f_r(w) with f: (Jet2 w[n]) -> Jet2 out[dim].
template <typename F>
void jet2_hessian(const std::vector<double>& w, int dim, F&& f, const double* weights, std::vector<double>& H) {
  const int n = static_cast<int>(w.size());
  std::vector<Jet2> wj(n), out(dim);
  H.assign(static_cast<size_t>(n) * n, 0.0);
  for (int A0 = 0; A0 < n; A0 += kJetSize)
    for (int B0 = A0; B0 < n; B0 += kJetSize) {
      for (int i = 0; i < n; ++i) {
        wj[i] = Jet2(w[i]);
        if (i >= A0 && i < A0 + kJetSize) wj[i].a.v[i - A0] = 1.0;
        if (i >= B0 && i < B0 + kJetSize) wj[i].v[i - B0] = Jet(1.0);
      }
      f(wj.data(), out.data());
      const int na = std::min(kJetSize, n - A0), nb = std::min(kJetSize, n - B0);
      for (int b = 0; b < nb; ++b)
        for (int a = 0; a < na; ++a) {
          double h = 0;
          for (int r = 0; r < dim; ++r) h += weights[r] * out[r].v[b].v[a];
          H[static_cast<size_t>(A0 + a) * n + B0 + b] = h;
          H[static_cast<size_t>(B0 + b) * n + A0 + a] = h;
        }
    }
}

}  // namespace

void Transcription::build_exact_hessian_pattern() {
  std::map<std::pair<int, int>, int> index;
  for (Element& el : elements_) {
    const int nc = static_cast<int>(el.cols.size());
    el.entry.assign(static_cast<size_t>(nc) * nc, -1);
    for (int a = 0; a < nc; ++a)
      for (int c = 0; c < nc; ++c) {
        if (el.cols[a] < el.cols[c]) continue;
        auto it = index.emplace(std::make_pair(el.cols[a], el.cols[c]), static_cast<int>(exact_entries_.size()));
        if (it.second) exact_entries_.push_back(it.first->first);
        el.entry[static_cast<size_t>(a) * nc + c] = it.first->second;
      }
  }
}

void Transcription::exact_hessian_structure(int* rows, int* cols) const {
  for (size_t e = 0; e < exact_entries_.size(); ++e) {
    rows[e] = exact_entries_[e].first;
    cols[e] = exact_entries_[e].second;
  }
}

void Transcription::node_hessian(const NodeFunction& fn, const double* z, int s, int k, const double* weights,
                                 std::vector<double>& H) const {
  // Inputs [x | u | p | t]; t = T·k/N maps to the duration column if T is free.
  const double* x = z + x_index(s, k);
  const double* u = nu_ ? z + u_index(s, k) : zero_.data();
  std::vector<double> w(x, x + nx_);
  w.insert(w.end(), u, u + nu_);
  if (np_) w.insert(w.end(), z + p0_, z + p0_ + np_);
  w.push_back(duration(z, s) * dt_dT(s, k));
  const int nxu = nx_ + nu_, nd = nxu + np_ + 1;
  std::vector<double> Hd;
  jet2_hessian(
      w, fn.dim(), [&](const Jet2* wj, Jet2* out) { fn(wj[nd - 1], wj, wj + nx_, np_ ? wj + nxu : nullptr, out); },
      weights, Hd);
  const bool freeT = T_[s] >= 0;
  const int nc = nd - 1 + (freeT ? 1 : 0);
  const double f = dt_dT(s, k);
  H.assign(static_cast<size_t>(nc) * nc, 0.0);
  for (int i = 0; i < nd - 1; ++i)
    for (int j = 0; j < nd - 1; ++j) H[i * nc + j] = Hd[i * nd + j];
  if (freeT) {
    for (int i = 0; i < nd - 1; ++i) H[i * nc + nc - 1] = H[(nc - 1) * nc + i] = f * Hd[i * nd + nd - 1];
    H[(nc - 1) * nc + nc - 1] = f * f * Hd[(nd - 1) * nd + nd - 1];
  }
}

bool Transcription::eval_exact_hessian(const double* z, double sigma, const double* lambda, double* values) const {
  std::fill(values, values + exact_entries_.size(), 0.0);
  std::vector<double> H, weights;
  for (const Element& el : elements_) {
    const int nc = static_cast<int>(el.cols.size());
    if (el.block >= 0) {
      const Block& b = blocks_[el.block];
      const Stage& st = pb_.stages[b.stage];
      weights.assign(lambda + b.row0, lambda + b.row0 + b.dim);
      switch (b.kind) {
        case Kind::Continuity: {
          const double *x0, *ua, *ub;
          interval_inputs(z, b.stage, b.node, x0, ua, ub);
          if (!integrate_hessian(interval_spec(b.stage, b.node), integ_, x0, ua, ub, np_ ? z + p0_ : nullptr,
                                 duration(z, b.stage), T_[b.stage] >= 0, weights.data(),
                                 st.lagrange.empty() ? 0.0 : sigma, H))
            return false;
          break;
        }
        case Kind::Transition:  // g = x_next - Φ
          for (double& v : weights) v = -v;
          node_hessian(st.transition, z, b.stage, b.node, weights.data(), H);
          break;
        case Kind::Path:
          node_hessian(st.path[b.item].g, z, b.stage, b.node, weights.data(), H);
          break;
        case Kind::Point:
          node_hessian(pb_.point_constraints[b.item].g, z, b.stage, b.node, weights.data(), H);
          break;
        case Kind::Link: {
          const auto& lc = pb_.link_constraints[b.item];
          std::vector<double> w(nc);
          for (int c = 0; c < nc; ++c) w[c] = z[b.cols[c]];
          jet2_hessian(
              w, b.dim, [&](const Jet2* wj, Jet2* out) { lc.g(wj, wj + nx_, np_ ? wj + 2 * nx_ : nullptr, out); },
              weights.data(), H);
          break;
        }
      }
    } else if (el.mayer_stage >= 0) {
      const Stage& st = pb_.stages[el.mayer_stage];
      node_hessian(st.mayer, z, el.mayer_stage, st.intervals, &sigma, H);
    } else {
      // ½|r|² as one scalar function of the node's inputs.
      const Residual& r = residuals_[el.residual];
      const NodeFunction& fn = pb_.stages[r.stage].residual;
      const NodeFunction half_square(
          1,
          [&fn](const auto& t, const auto* x, const auto* u, const auto* p, auto* out) {
            using T = std::decay_t<decltype(t)>;
            std::vector<T> v(fn.dim());
            fn(t, x, u, p, v.data());
            out[0] = T(0.0);
            for (const T& vi : v) out[0] += 0.5 * vi * vi;
          },
          SecondOrder{});
      node_hessian(half_square, z, r.stage, r.node, &sigma, H);
    }
    for (size_t i = 0; i < H.size(); ++i)
      if (el.entry[i] >= 0) values[el.entry[i]] += H[i];
  }
  for (size_t i = 0; i < exact_entries_.size(); ++i)
    if (!std::isfinite(values[i])) return false;
  return true;
}

}  // namespace bodytwin::ocp
