#pragma once
/// \file
/// Analytical partial derivatives of inverse dynamics τ = ID(q, q̇, q̈)
/// (the RNEA of rnea.hpp) with respect to q and q̇, in the spirit of
/// Carpentier & Mansard, "Analytical derivatives of rigid body dynamics
/// algorithms", RSS 2018: one RNEA, one extra forward/backward sweep and a
/// walk over each joint's ancestors, with every vector in world coordinates
/// (data.hpp). ∂τ/∂q̈ = M comes out of the same sweep (the CRBA's M_ij =
/// S_j·(Ic_i S_i)).
///
/// Derivation (single-DoF joints; S_j, v, a, f world motion/force vectors;
/// × the motion and ×* the force cross product; λ(j) the parent of j; k ⪰ i
/// the bodies of i's subtree). Moving q_j carries j's subtree rigidly, so any
/// world quantity X built from the subtree changes by S_j × X, except for the
/// parts that come from j's ancestors:
///   ∂S_i/∂q_j = S_j × S_i,   ∂v_k/∂q_j = S_j × v_k − w_j,
///   ∂a_k/∂q_j = S_j × a_k − S_j × a_λ(j) + (v_k − v_λ(j)) × w_j,
///   ∂v_k/∂q̇_j = S_j,         ∂a_k/∂q̇_j = S_j × v_k − 2 w_j,
/// with w_j = S_j × v_λ(j) (j ⪯ k). The body force f_k = I_k a_k + v_k ×* I_k v_k
/// (I_k world inertia) then gives, summed over the subtree of i with the
/// composite inertia Ic_i = Σ I_k, momentum h_i = Σ I_k v_k and the symmetric
/// C_i = Σ (I_k [v_k×] + [v_k×]ᵀ I_k):
///   ∂F_i/∂q_j = S_j ×* F_i − Ic_i A_j + C_i w_j − w_j ×* h_i,
///     A_j = S_j × a_λ(j) + v_λ(j) × w_j,
///   ∂F_i/∂q̇_j = −2 Ic_i w_j − C_i S_j + S_j ×* h_i,
/// and, because S_i·(S_j ×* F) + (S_j × S_i)·F = 0, for j ⪯ i (ancestor or i):
///   ∂τ_i/∂q_j = −u_i·A_j + z_i·w_j + e_i·S_j,   ∂τ_i/∂q̇_j = −2 u_i·w_j − z_i·S_j,
///     u_i = Ic_i S_i,  z_i = C_i S_i + S_i ×* h_i,  e_i = −S_i ×* F^ext_i,
/// and for j a strict descendant of i: ∂τ_i/∂q_j = S_i·∂F_j/∂q_j,
/// ∂τ_i/∂q̇_j = S_i·∂F_j/∂q̇_j; zero for DoFs on other branches. External
/// forces are fixed in the world (dynamics_common.hpp), so only the inertial
/// part of F carries the S_j ×* F term; F^ext_i (their subtree sum) gives e_i.
///
/// Templated on the scalar; the tests check it against central differences
/// and against Jet AD through the RNEA.

#include "model/rnea.hpp"

namespace bodytwin {

/// C = I [v×] + [v×]ᵀ I for a world inertia I = (m, h, Ī) (spatial.hpp) and a
/// motion v = (ω; v_o), in the compact form its structure allows:
///   C = [[A, [c×]], [−[c×], 0]],  A = P + Pᵀ,  P = Ī [ω×] + [h×][v_o×],  c = h × ω − m v_o
/// (the lower-right block m[ω×] + m[ω×]ᵀ vanishes, and the off-diagonal one is
/// [h×][ω×] − [ω×][h×] − m[v_o×] = [(h × ω − m v_o)×]). Nine numbers instead
/// of 36, summed over subtrees like the matrices they stand for.
template <typename S>
struct VelocityInertiaTerm {
  Mat3<S> A = Mat3<S>::Zero();
  Vec3<S> c = Vec3<S>::Zero();
  static VelocityInertiaTerm of(const SpatialInertia<S>& I, const Vec6<S>& v) {
    const Vec3<S> w = v.template head<3>(), vo = v.template tail<3>();
    // [h×][v_o×] = v_o hᵀ − (h·v_o) 1
    Mat3<S> P = I.I * skew<S>(w) + vo * I.h.transpose();
    P.diagonal().array() -= I.h.dot(vo);
    VelocityInertiaTerm t;
    t.A = P + P.transpose();
    t.c = I.h.cross(w) - I.m * vo;
    return t;
  }
  Vec6<S> operator*(const Vec6<S>& x) const {
    const Vec3<S> xw = x.template head<3>(), xv = x.template tail<3>();
    Vec6<S> out;
    out.template head<3>() = A * xw + c.cross(xv);
    out.template tail<3>() = -c.cross(xw);
    return out;
  }
  VelocityInertiaTerm& operator+=(const VelocityInertiaTerm& o) {
    A += o.A;
    c += o.c;
    return *this;
  }
};

/// Workspace and results of rnea_derivatives (sized once from the model).
template <typename S>
struct RneaDerivativesTpl {
  explicit RneaDerivativesTpl(const ModelTpl<S>& model)
      : w(model.nv()),
        A(model.nv()),
        hc(model.nv()),
        fext(model.nv()),
        Ic(model.nv()),
        C(model.nv()),
        dtau_dq(RowMatX<S>::Zero(model.nv(), model.nv())),
        dtau_dqd(RowMatX<S>::Zero(model.nv(), model.nv())) {}
  std::vector<Vec6<S>> w, A;              ///< per joint j: S_j × v_λ(j) and A_j (file comment), world
  std::vector<Vec6<S>> hc, fext;          ///< subtree momentum h_i and external force F^ext_i, world
  std::vector<SpatialInertia<S>> Ic;      ///< composite inertia of the subtree of i, world
  std::vector<VelocityInertiaTerm<S>> C;  ///< Σ_k (I_k [v_k×] + [v_k×]ᵀ I_k) over the subtree, world
  RowMatX<S> dtau_dq;                     ///< ∂τ/∂q (nv × nv) [N·m/rad | N/m | ...]
  RowMatX<S> dtau_dqd;                    ///< ∂τ/∂q̇ (nv × nv) [N·m·s/rad | ...]
};
using RneaDerivatives = RneaDerivativesTpl<double>;

namespace detail {

/// rnea_derivatives once data holds the poses, world subspaces and inertias,
/// velocities and accelerations (data.X_0, oS, oI, ov, oa) at (q, q̇, q̈), as
/// rnea() and aba() leave them: the body forces and τ are computed here.
template <typename S>
void rnea_derivatives_at_motion(const ModelTpl<S>& model, DataTpl<S>& data, RneaDerivativesTpl<S>& dd,
                                const std::vector<Vec6<S>>& f_ext) {
  const int n = model.nv();
  Vec6<S> a_base;
  a_base << S(0), S(0), S(0), -model.gravity;
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    const Vec6<S>& s = data.oS[i];
    const Vec6<S> vp = p < 0 ? Vec6<S>(Vec6<S>::Zero()) : data.ov[p];
    const Vec6<S>& ap = p < 0 ? a_base : data.oa[p];
    dd.w[i] = cross_motion<S>(s, vp);
    dd.A[i] = cross_motion<S>(s, ap) + cross_motion<S>(vp, dd.w[i]);
    const SpatialInertia<S>& I = data.oI[i];
    dd.Ic[i] = I;
    dd.hc[i] = I * data.ov[i];
    data.of[i] = I * data.oa[i] + cross_force<S>(data.ov[i], dd.hc[i]);  // RNEA eq. 5.9, f_ext below
    dd.C[i] = VelocityInertiaTerm<S>::of(I, data.ov[i]);
    if (f_ext.empty()) {
      dd.fext[i].setZero();
    } else {
      dd.fext[i] = f_ext[i];
      data.of[i] -= f_ext[i];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    // data.of[i] holds the subtree's force now: every child was added below.
    const Vec6<S>& s = data.oS[i];
    data.tau[i] = s.dot(data.of[i]);
    const SpatialInertia<S>& Ic = dd.Ic[i];
    const Vec6<S> u = Ic * s;
    const Vec6<S> Cs = dd.C[i] * s;
    const Vec6<S> z = Cs + cross_force<S>(s, dd.hc[i]);
    const Vec6<S> e = -cross_force<S>(s, dd.fext[i]);
    const Vec6<S> F_inertial = data.of[i] + dd.fext[i];
    const Vec6<S> dF_dq =
        cross_force<S>(s, F_inertial) - Ic * dd.A[i] + dd.C[i] * dd.w[i] - cross_force<S>(dd.w[i], dd.hc[i]);
    const Vec6<S> dF_dqd = S(-2) * (Ic * dd.w[i]) - Cs + cross_force<S>(s, dd.hc[i]);
    for (int j = i; j >= 0; j = model.parent[j]) {
      const Vec6<S>& sj = data.oS[j];
      dd.dtau_dq(i, j) = -u.dot(dd.A[j]) + z.dot(dd.w[j]) + e.dot(sj);
      dd.dtau_dqd(i, j) = S(-2) * u.dot(dd.w[j]) - z.dot(sj);
      data.M(i, j) = u.dot(sj);
      data.M(j, i) = data.M(i, j);
      if (j != i) {
        dd.dtau_dq(j, i) = sj.dot(dF_dq);
        dd.dtau_dqd(j, i) = sj.dot(dF_dqd);
      }
    }
    const int p = model.parent[i];
    if (p >= 0) {
      data.of[p] += data.of[i];
      dd.Ic[p] += dd.Ic[i];
      dd.C[p] += dd.C[i];
      dd.hc[p] += dd.hc[i];
      dd.fext[p] += dd.fext[i];
    }
  }
}

}  // namespace detail

/// ∂τ/∂q and ∂τ/∂q̇ into dd.dtau_dq, dd.dtau_dqd; τ itself into data.tau and
/// the mass matrix ∂τ/∂q̈ into data.M (both triangles). Arguments as for
/// rnea(): q, q̇, q̈ (dim nv, SI), f_ext empty or one world force per body.
template <typename S, typename VecQ, typename VecV, typename VecA>
void rnea_derivatives(const ModelTpl<S>& model, DataTpl<S>& data, RneaDerivativesTpl<S>& dd, const VecQ& q,
                      const VecV& qd, const VecA& qdd, const std::vector<Vec6<S>>& f_ext = {}) {
  if (static_cast<int>(dd.w.size()) != model.nv())
    throw InputError("rnea derivatives: the workspace was built for another model");
  rnea(model, data, q, qd, qdd, f_ext);  // the poses and motion (the forces are recomputed below)
  detail::rnea_derivatives_at_motion(model, data, dd, f_ext);
}

}  // namespace bodytwin
