// Exact (AD) sensitivities against central finite differences: one interval
// of each integrator, and the whole NLP (gradient, Jacobian, Gauss–Newton and
// exact Hessians).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ocp/integrator.hpp"
#include "ocp/transcription.hpp"

namespace bodytwin::ocp {
namespace {

/// A forced, damped pendulum whose right-hand side uses every input kind.
struct TestOde {
  template <typename T>
  void operator()(const T& t, const T* x, const T* u, const T* p, T* xdot) const {
    using std::sin;
    xdot[0] = x[1];
    xdot[1] = -p[0] * sin(x[0]) - p[1] * x[1] + u[0] + 0.3 * u[1] * x[0] + 0.5 * sin(2.0 * t);
  }
};
struct TestLagrange {
  template <typename T>
  void operator()(const T& t, const T* x, const T* u, const T* p, T* out) const {
    using std::cos;
    out[0] = u[0] * u[0] + p[0] * x[0] * x[0] + cos(t) * u[1];
  }
};

/// max_ij |A - B| / max(|A_ij|, 1e-3 max|A|): relative error with a floor
/// for entries that are tiny compared with the matrix.
double rel_error(const std::vector<double>& ad, const std::vector<double>& fd) {
  double amax = 0, err = 0;
  for (double v : ad) amax = std::max(amax, std::abs(v));
  for (size_t i = 0; i < ad.size(); ++i)
    err = std::max(err, std::abs(ad[i] - fd[i]) / std::max(std::abs(ad[i]), 1e-3 * amax));
  return err;
}

/// The interval inputs [x0 (2) | ua (2) | ub (2 if pwl) | p (2) | T] the
/// interval checks differentiate at.
std::vector<double> interval_point(bool pwl) {
  std::vector<double> w = {0.7, -0.4, 1.2, -0.8, 0.5, 0.9, 9.81 / 0.6, 0.35, 2.5};
  if (!pwl) w.erase(w.begin() + 4, w.begin() + 6);
  return w;
}

void check_interval(const IntegratorOptions& opt, bool pwl, double h) {
  const NodeFunction f(2, TestOde{}), L(1, TestLagrange{});
  IntervalSpec spec{&f, &L, pwl, 2, 2, 2, 3, 10};
  const std::vector<double> w = interval_point(pwl);
  const int nw = static_cast<int>(w.size());
  auto run = [&](const std::vector<double>& v, double* x1, double& q) {
    const double* ub = pwl ? &v[4] : &v[2];
    const int p0 = pwl ? 6 : 4;
    return integrate_interval<double>(spec, opt, &v[0], &v[2], ub, &v[p0], v[nw - 1], x1, q);
  };
  IntervalResult r;
  const int p0 = pwl ? 6 : 4;
  ASSERT_TRUE(integrate_with_sensitivities(spec, opt, &w[0], &w[2], pwl ? &w[4] : &w[2], &w[p0], w[nw - 1], true, r));
  ASSERT_EQ(r.ncols, nw);
  // Values of the AD run equal the plain run.
  double x1[2], q;
  ASSERT_TRUE(run(w, x1, q));
  EXPECT_NEAR(r.x1[0], x1[0], 1e-14);
  EXPECT_NEAR(r.q, q, 1e-14);

  std::vector<double> ad(r.dx1), fd(3 * nw);
  ad.insert(ad.end(), r.dq.begin(), r.dq.end());
  std::vector<double> fdx(2 * nw), fdq(nw);
  for (int c = 0; c < nw; ++c) {
    std::vector<double> wp = w, wm = w;
    const double step = h * std::max(1.0, std::abs(w[c]));
    wp[c] += step;
    wm[c] -= step;
    double xp[2], xm[2], qp, qm;
    ASSERT_TRUE(run(wp, xp, qp));
    ASSERT_TRUE(run(wm, xm, qm));
    for (int i = 0; i < 2; ++i) fdx[i * nw + c] = (xp[i] - xm[i]) / (2 * step);
    fdq[c] = (qp - qm) / (2 * step);
  }
  fd = fdx;
  fd.insert(fd.end(), fdq.begin(), fdq.end());
  EXPECT_LE(rel_error(ad, fd), 1e-6);
}

IntegratorOptions rk4_three_substeps() {
  IntegratorOptions opt;
  opt.method = IntegratorMethod::RK4;
  opt.substeps = 3;
  return opt;
}

/// RKF45 with tight tolerances: the step sequence is frozen in the AD runs,
/// so the neglected derivative of the step-size choice is of the order of rtol.
IntegratorOptions tight_rkf45() {
  IntegratorOptions opt;
  opt.method = IntegratorMethod::RKF45;
  opt.rtol = 1e-11;
  opt.atol = 1e-13;
  return opt;
}

TEST(OcpSensitivities, Rk4IntervalMatchesCentralDifferences) {
  check_interval(rk4_three_substeps(), true, 1e-5);
  check_interval(rk4_three_substeps(), false, 1e-5);
}

TEST(OcpSensitivities, Rkf45IntervalMatchesCentralDifferences) { check_interval(tight_rkf45(), true, 1e-4); }

/// The exact second-order sensitivities of one interval (integrate_hessian:
/// ∇² of wxᵀx1 + wq·q w.r.t. [x0 | ua | ub | p | T]) against central
/// differences of the exact first-order ones (integrate_with_sensitivities).
void check_interval_hessian(const IntegratorOptions& opt, bool pwl, double h) {
  const NodeFunction f(2, TestOde{}, SecondOrder{}), L(1, TestLagrange{}, SecondOrder{});
  IntervalSpec spec{&f, &L, pwl, 2, 2, 2, 3, 10};
  const std::vector<double> w = interval_point(pwl);
  const int nw = static_cast<int>(w.size()), p0 = pwl ? 6 : 4;
  const double wx[2] = {0.8, -1.3}, wq = 0.6;
  std::vector<double> H;
  ASSERT_TRUE(integrate_hessian(spec, opt, &w[0], &w[2], pwl ? &w[4] : &w[2], &w[p0], w[nw - 1], true, wx, wq, H));
  ASSERT_EQ(H.size(), static_cast<size_t>(nw) * nw);
  // Gradient of the weighted sum from the first-order sensitivities.
  auto gradient = [&](const std::vector<double>& v, std::vector<double>& g) {
    IntervalResult r;
    ASSERT_TRUE(integrate_with_sensitivities(spec, opt, &v[0], &v[2], pwl ? &v[4] : &v[2], &v[p0], v[nw - 1], true, r));
    g.assign(nw, 0.0);
    for (int c = 0; c < nw; ++c) g[c] = wq * r.dq[c] + wx[0] * r.dx1[c] + wx[1] * r.dx1[nw + c];
  };
  std::vector<double> fd(H.size()), gp, gm;
  for (int c = 0; c < nw; ++c) {
    std::vector<double> wp = w, wm = w;
    const double step = h * std::max(1.0, std::abs(w[c]));
    wp[c] += step;
    wm[c] -= step;
    gradient(wp, gp);
    gradient(wm, gm);
    for (int r = 0; r < nw; ++r) fd[r * nw + c] = (gp[r] - gm[r]) / (2 * step);
  }
  EXPECT_LE(rel_error(H, fd), 1e-6);
  for (int r = 0; r < nw; ++r)
    for (int c = 0; c < nw; ++c) EXPECT_EQ(H[r * nw + c], H[c * nw + r]);
}

TEST(OcpSensitivities, Rkf45IntervalHessianMatchesDifferencesOfSensitivities) {
  check_interval_hessian(tight_rkf45(), true, 1e-4);
  check_interval_hessian(tight_rkf45(), false, 1e-4);
}

TEST(OcpSensitivities, Rk4IntervalHessianMatchesDifferencesOfSensitivities) {
  check_interval_hessian(rk4_three_substeps(), true, 1e-5);
}

TEST(OcpSensitivities, Sdirk2IntervalMatchesCentralDifferences) {
  IntegratorOptions opt;
  opt.method = IntegratorMethod::SDIRK2;
  opt.substeps = 3;
  // The stage equations are solved to 1e-11: differences of step 1e-5 see
  // that as noise of ~1e-6 relative.
  check_interval(opt, true, 1e-5);
  check_interval(opt, false, 1e-5);
}

/// ẋ = −λ(x − cos t), λ = 2000/s: the stiff mode an explicit method must
/// resolve (RK4 needs |λ|·h < 2.78, here λh = 400) and an L-stable one damps.
struct StiffOde {
  template <typename T>
  void operator()(const T& t, const T* x, const T* u, const T*, T* xdot) const {
    using std::cos;
    xdot[0] = -2000.0 * (x[0] - cos(t)) + u[0];
  }
};

TEST(OcpSensitivities, Sdirk2IsStableWhereRk4DivergesAndItsJetPathAgrees) {
  const NodeFunction f(1, StiffOde{});
  IntervalSpec spec{&f, nullptr, true, 1, 1, 0, 0, 5};  // interval 0 of 5 over T = 1 s: h = 0.2 s
  const double x0 = 3.0, ua = 0.0, ub = 0.0;
  double x1 = 0, q = 0;
  IntegratorOptions opt;
  opt.method = IntegratorMethod::RK4;
  opt.substeps = 1;
  const bool rk4 = integrate_interval<double>(spec, opt, &x0, &ua, &ub, nullptr, 1.0, &x1, q);
  EXPECT_TRUE(!rk4 || std::abs(x1) > 1e6) << x1;  // |R(−400)| ≈ 1e9: diverged
  opt.method = IntegratorMethod::SDIRK2;
  opt.substeps = 2;
  ASSERT_TRUE(integrate_interval<double>(spec, opt, &x0, &ua, &ub, nullptr, 1.0, &x1, q));
  // The solution sits on the slow manifold x ≈ cos t: within 1 % of cos(0.2),
  // the start transient (3 − 1 at t = 0) damped out (L-stability: the step's
  // amplification R(z) → 0 as z → −∞; here |R(−200)|² ≈ 5e-4).
  EXPECT_NEAR(x1, std::cos(0.2), 0.01);
  // The Jet instance of the same scheme (used by exact Hessians) gives the same value.
  Jet xj(x0), uaj(ua), ubj(ub), x1j, qj;
  xj.v[0] = 1.0;
  ASSERT_TRUE(integrate_interval<Jet>(spec, opt, &xj, &uaj, &ubj, nullptr, Jet(1.0), &x1j, qj));
  EXPECT_NEAR(x1j.a, x1, 1e-9);
  IntervalResult r;
  ASSERT_TRUE(integrate_with_sensitivities(spec, opt, &x0, &ua, &ub, nullptr, 1.0, false, r));
  EXPECT_NEAR(x1j.v[0], r.dx1[0], 1e-8);  // ∂x1/∂x0, tiny: the start is forgotten
}

TEST(OcpSensitivities, EulerAndMidpointIntervals) {
  IntegratorOptions opt;
  opt.method = IntegratorMethod::Euler;
  check_interval(opt, true, 1e-5);
  opt.method = IntegratorMethod::RK2;
  check_interval(opt, false, 1e-5);
}

/// Two stages using every kind of NLP block: free duration, parameters,
/// transition, path, point, link, Lagrange, Mayer and residual terms.
Problem full_problem(ControlInterpolation ci) {
  Problem pb;
  pb.state_names = {"a", "b"};
  pb.control_names = {"u", "w"};
  pb.parameter_names = {"k", "c"};
  pb.controls = ci;
  for (int s = 0; s < 2; ++s) {
    Stage st;
    st.name = s ? "second" : "first";
    st.dynamics = NodeFunction(2, TestOde{}, SecondOrder{});
    st.lagrange = NodeFunction(1, TestLagrange{}, SecondOrder{});
    st.intervals = 3 + s;
    st.duration = 0.8;
    st.free_duration = s == 0;
    st.path.push_back({"ring",
                       NodeFunction(
                           1,
                           [](const auto& t, const auto* x, const auto* u, const auto* p, auto* o) {
                             o[0] = x[0] * x[1] + u[1] * p[1] + t * x[0];
                           },
                           SecondOrder{}),
                       {-1},
                       {1}});
    pb.stages.push_back(std::move(st));
  }
  pb.stages[0].transition = NodeFunction(
      2,
      [](const auto& t, const auto* x, const auto* u, const auto* p, auto* o) {
        o[0] = x[0] + 0.1 * t;
        o[1] = -p[1] * x[1] + u[0] * x[0];
      },
      SecondOrder{});
  pb.stages[0].mayer = NodeFunction(
      1, [](const auto& t, const auto* x, const auto*, const auto* p, auto* o) { o[0] = t * t * x[0] + x[1] * p[0]; },
      SecondOrder{});
  pb.stages[1].continue_controls = false;
  pb.point_constraints.push_back({"mid",
                                  0,
                                  2,
                                  NodeFunction(
                                      2,
                                      [](const auto& t, const auto* x, const auto* u, const auto*, auto* o) {
                                        o[0] = x[0] * x[0] + t;
                                        o[1] = u[0] * x[1];
                                      },
                                      SecondOrder{}),
                                  {0, 0},
                                  {0, 0}});
  pb.link_constraints.push_back({"periodic",
                                 0,
                                 0,
                                 1,
                                 -1,
                                 LinkFunction(
                                     2,
                                     [](const auto* xa, const auto* xb, const auto* p, auto* o) {
                                       o[0] = xb[0] - xa[0] * p[0];
                                       o[1] = xb[1] - xa[1] * xb[0];
                                     },
                                     SecondOrder{}),
                                 {0, 0},
                                 {0, 0}});
  return pb;
}

NodeFunction test_residual() {
  return NodeFunction(
      2,
      [](const auto& t, const auto* x, const auto* u, const auto*, auto* o) {
        o[0] = x[0] * u[1] - t;
        o[1] = 0.5 * u[0];
      },
      SecondOrder{});
}

void check_nlp(ControlInterpolation ci) {
  Problem pb = full_problem(ci);
  pb.stages[0].residual = test_residual();
  pb.validate();
  IntegratorOptions io;
  Transcription tr(pb, io);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.8, 0.8);
  std::vector<double> z(tr.n());
  for (double& v : z) v = U(rng);
  z[tr.p_index()] = 2.0;
  z[tr.duration_index(0)] = 0.9;

  std::vector<double> grad(tr.n()), jac(tr.nnz_jacobian());
  ASSERT_TRUE(tr.eval_derivatives(z.data(), grad.data(), jac.data()));
  std::vector<int> rows(tr.nnz_jacobian()), cols(tr.nnz_jacobian());
  tr.jacobian_structure(rows.data(), cols.data());
  std::vector<double> J(static_cast<size_t>(tr.m()) * tr.n(), 0.0);
  for (int e = 0; e < tr.nnz_jacobian(); ++e) {
    ASSERT_TRUE(rows[e] >= 0 && rows[e] < tr.m() && cols[e] >= 0 && cols[e] < tr.n());
    J[static_cast<size_t>(rows[e]) * tr.n() + cols[e]] += jac[e];
  }
  std::vector<double> Jfd(J.size()), gfd(tr.n()), gp(tr.m()), gm(tr.m());
  for (int c = 0; c < tr.n(); ++c) {
    std::vector<double> zp = z, zm = z;
    const double h = 1e-6;
    zp[c] += h;
    zm[c] -= h;
    double fp, fm;
    ASSERT_TRUE(tr.eval(zp.data(), fp, gp.data()));
    ASSERT_TRUE(tr.eval(zm.data(), fm, gm.data()));
    gfd[c] = (fp - fm) / (2 * h);
    for (int r = 0; r < tr.m(); ++r) Jfd[static_cast<size_t>(r) * tr.n() + c] = (gp[r] - gm[r]) / (2 * h);
  }
  EXPECT_LE(rel_error(grad, gfd), 1e-6);
  EXPECT_LE(rel_error(J, Jfd), 1e-6);
  // Every nonzero of the finite-difference Jacobian lies in the declared structure.
  for (size_t i = 0; i < J.size(); ++i)
    if (std::abs(Jfd[i]) > 1e-7) {
      EXPECT_NE(J[i], 0.0) << tr.constraint_names()[i / tr.n()] << " / " << tr.variable_names()[i % tr.n()];
    }
}

// The element shares of grad f (what the block quasi-Newton Hessian of
// ocp/block_sr1.hpp differences) add up to grad f, on the problem with every
// kind of objective term (Lagrange, Mayer, residual).
TEST(OcpSensitivities, ElementObjectiveSharesAddUpToTheGradient) {
  Problem pb = full_problem(ControlInterpolation::PiecewiseLinear);
  pb.stages[0].residual = test_residual();
  pb.validate();
  Transcription tr(pb, IntegratorOptions{});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.8, 0.8);
  std::vector<double> z(tr.n());
  for (double& v : z) v = U(rng);
  z[tr.p_index()] = 2.0;
  z[tr.duration_index(0)] = 0.9;
  std::vector<double> grad(tr.n()), jac(tr.nnz_jacobian()), shares(tr.element_objective_size(), NAN);
  ASSERT_GT(tr.element_objective_size(), 0);
  ASSERT_TRUE(tr.eval_derivatives(z.data(), grad.data(), jac.data(), shares.data()));
  std::vector<double> sum(tr.n(), 0.0);
  int with_share = 0;
  for (int e = 0; e < tr.element_count(); ++e) {
    const auto at = tr.element_first_order(e);
    if (at.objective0 < 0) continue;
    ++with_share;
    const auto& cols = tr.element_columns(e);
    for (size_t c = 0; c < cols.size(); ++c) sum[cols[c]] += shares[at.objective0 + c];
  }
  EXPECT_GE(with_share, 3);  // Lagrange intervals, the Mayer term and the residual nodes
  for (int i = 0; i < tr.n(); ++i) EXPECT_NEAR(sum[i], grad[i], 1e-12 * (1 + std::abs(grad[i]))) << i;
}

TEST(OcpSensitivities, WholeNlpPiecewiseLinear) { check_nlp(ControlInterpolation::PiecewiseLinear); }
TEST(OcpSensitivities, WholeNlpPiecewiseConstant) { check_nlp(ControlInterpolation::PiecewiseConstant); }

/// The exact Hessian of σ f + λᵀ g against central differences of the exact
/// gradient σ ∇f + Jᵀλ, on the problem with every block kind.
void check_exact_hessian(ControlInterpolation ci, IntegratorMethod method) {
  Problem pb = full_problem(ci);
  pb.stages[1].residual = test_residual();
  ASSERT_EQ(pb.first_without_second_order(), "");
  IntegratorOptions io;
  io.method = method;
  io.substeps = 2;
  Transcription tr(pb, io);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.8, 0.8);
  std::vector<double> z(tr.n()), lambda(tr.m());
  for (double& v : z) v = U(rng);
  for (double& v : lambda) v = 2 * U(rng);
  z[tr.p_index()] = 2.0;
  z[tr.duration_index(0)] = 0.9;
  const double sigma = 0.7;
  std::vector<double> H(tr.nnz_exact_hessian());
  ASSERT_TRUE(tr.eval_exact_hessian(z.data(), sigma, lambda.data(), H.data()));
  std::vector<int> hr(H.size()), hc(H.size());
  tr.exact_hessian_structure(hr.data(), hc.data());
  const int n = tr.n();
  std::vector<double> dense(static_cast<size_t>(n) * n, 0.0), fd(dense.size());
  for (size_t e = 0; e < H.size(); ++e) {
    ASSERT_GE(hr[e], hc[e]);  // lower triangle, as IPOPT wants
    dense[hr[e] * n + hc[e]] = dense[hc[e] * n + hr[e]] = H[e];
  }
  std::vector<int> jr(tr.nnz_jacobian()), jc(tr.nnz_jacobian());
  tr.jacobian_structure(jr.data(), jc.data());
  auto lagrangian_gradient = [&](const std::vector<double>& at, std::vector<double>& out) {
    std::vector<double> grad(n), jac(tr.nnz_jacobian());
    ASSERT_TRUE(tr.eval_derivatives(at.data(), grad.data(), jac.data()));
    out.assign(n, 0.0);
    for (int i = 0; i < n; ++i) out[i] = sigma * grad[i];
    for (int e = 0; e < tr.nnz_jacobian(); ++e) out[jc[e]] += lambda[jr[e]] * jac[e];
  };
  std::vector<double> gp, gm;
  for (int c = 0; c < n; ++c) {
    std::vector<double> zp = z, zm = z;
    const double h = 1e-5;
    zp[c] += h;
    zm[c] -= h;
    lagrangian_gradient(zp, gp);
    lagrangian_gradient(zm, gm);
    for (int r = 0; r < n; ++r) fd[r * n + c] = (gp[r] - gm[r]) / (2 * h);
  }
  EXPECT_LE(rel_error(dense, fd), 1e-6);
  for (size_t i = 0; i < dense.size(); ++i)
    if (std::abs(fd[i]) > 1e-6) {
      EXPECT_NE(dense[i], 0.0) << tr.variable_names()[i / n] << " / " << tr.variable_names()[i % n];
    }
}

TEST(OcpSensitivities, ExactHessianPiecewiseLinearRk4) {
  check_exact_hessian(ControlInterpolation::PiecewiseLinear, IntegratorMethod::RK4);
}
TEST(OcpSensitivities, ExactHessianPiecewiseConstantRk2) {
  check_exact_hessian(ControlInterpolation::PiecewiseConstant, IntegratorMethod::RK2);
}

TEST(OcpSensitivities, GaussNewtonHessianIsExactForLinearResiduals) {
  // With residuals linear in the variables, J_rᵀ J_r is the exact Hessian of ½|r|².
  Problem pb;
  pb.state_names = {"x", "v"};
  pb.control_names = {"u"};
  pb.parameter_names = {"offset"};
  Stage st;
  st.dynamics = NodeFunction(2, [](const auto&, const auto* x, const auto* u, const auto*, auto* o) {
    o[0] = x[1];
    o[1] = u[0];
  });
  st.intervals = 4;
  st.free_duration = true;
  st.residual = NodeFunction(3, [](const auto& t, const auto* x, const auto* u, const auto* p, auto* o) {
    o[0] = 2.0 * x[0] - p[0] - 0.5 * t;
    o[1] = 0.3 * u[0] + x[1];
    o[2] = t - 1.0;
  });
  pb.stages.push_back(st);
  IntegratorOptions io;
  Transcription tr(pb, io);
  std::vector<double> z(tr.n(), 0.3), grad(tr.n()), gp(tr.n()), gm(tr.n()), jac(tr.nnz_jacobian());
  std::vector<double> H(tr.nnz_hessian());
  ASSERT_TRUE(tr.eval_gauss_newton(z.data(), 1.0, H.data()));
  std::vector<int> hr(H.size()), hc(H.size());
  tr.hessian_structure(hr.data(), hc.data());
  std::vector<double> dense(static_cast<size_t>(tr.n()) * tr.n(), 0.0), fd(dense.size());
  for (size_t e = 0; e < H.size(); ++e) {
    ASSERT_GE(hr[e], hc[e]);  // lower triangle, as IPOPT wants
    dense[hr[e] * tr.n() + hc[e]] = dense[hc[e] * tr.n() + hr[e]] = H[e];
  }
  for (int c = 0; c < tr.n(); ++c) {
    std::vector<double> zp = z, zm = z;
    zp[c] += 1e-5;
    zm[c] -= 1e-5;
    ASSERT_TRUE(tr.eval_derivatives(zp.data(), gp.data(), jac.data()));
    ASSERT_TRUE(tr.eval_derivatives(zm.data(), gm.data(), jac.data()));
    for (int r = 0; r < tr.n(); ++r) fd[r * tr.n() + c] = (gp[r] - gm[r]) / 2e-5;
  }
  EXPECT_LE(rel_error(dense, fd), 1e-6);
}

}  // namespace
}  // namespace bodytwin::ocp
