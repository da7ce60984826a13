#include "ocp/integrator.hpp"

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

#include "model/scalar.hpp"

namespace bodytwin::ocp {
namespace {

/// Butcher tableau of an explicit RK method (at most 6 stages).
struct Tableau {
  int s = 0;
  double c[6] = {};
  double a[6][6] = {};
  double b[6] = {};  ///< weights of the solution that is propagated
  double e[6] = {};  ///< b - b_embedded: local error estimate weights (adaptive only)
};

Tableau euler() {
  Tableau t;
  t.s = 1;
  t.b[0] = 1;
  return t;
}

Tableau midpoint() {
  Tableau t;
  t.s = 2;
  t.c[1] = 0.5;
  t.a[1][0] = 0.5;
  t.b[1] = 1;
  return t;
}

Tableau rk4() {
  Tableau t;
  t.s = 4;
  t.c[1] = t.c[2] = 0.5;
  t.c[3] = 1;
  t.a[1][0] = 0.5;
  t.a[2][1] = 0.5;
  t.a[3][2] = 1;
  t.b[0] = t.b[3] = 1.0 / 6;
  t.b[1] = t.b[2] = 1.0 / 3;
  return t;
}

/// Fehlberg's 4(5) pair (E. Fehlberg, NASA TR R-315, 1969, table III).
Tableau rkf45() {
  Tableau t;
  t.s = 6;
  const double c[6] = {0, 1.0 / 4, 3.0 / 8, 12.0 / 13, 1, 1.0 / 2};
  const double a[6][5] = {{0, 0, 0, 0, 0},
                          {1.0 / 4, 0, 0, 0, 0},
                          {3.0 / 32, 9.0 / 32, 0, 0, 0},
                          {1932.0 / 2197, -7200.0 / 2197, 7296.0 / 2197, 0, 0},
                          {439.0 / 216, -8, 3680.0 / 513, -845.0 / 4104, 0},
                          {-8.0 / 27, 2, -3544.0 / 2565, 1859.0 / 4104, -11.0 / 40}};
  const double b4[6] = {25.0 / 216, 0, 1408.0 / 2565, 2197.0 / 4104, -1.0 / 5, 0};
  const double b5[6] = {16.0 / 135, 0, 6656.0 / 12825, 28561.0 / 56430, -9.0 / 50, 2.0 / 55};
  for (int i = 0; i < 6; ++i) {
    t.c[i] = c[i];
    for (int j = 0; j < 5; ++j) t.a[i][j] = a[i][j];
    t.b[i] = b5[i];
    t.e[i] = b5[i] - b4[i];
  }
  return t;
}

const Tableau& tableau(IntegratorMethod m) {
  static const Tableau e = euler(), m2 = midpoint(), r4 = rk4(), f45 = rkf45();
  switch (m) {
    case IntegratorMethod::Euler:
      return e;
    case IntegratorMethod::RK2:
      return m2;
    case IntegratorMethod::RK4:
      return r4;
    case IntegratorMethod::RKF45:
      return f45;
    case IntegratorMethod::SDIRK2:
      break;  // implicit: sdirk2_step
  }
  return r4;
}

/// Workspace and right-hand side of dz/dτ for one interval.
template <typename T>
struct IntervalOde {
  const IntervalSpec& spec;
  const T* ua;
  const T* ub;
  const T* p;
  T h;  // interval length [s]
  int nz;
  std::vector<T> u, xdot;

  IntervalOde(const IntervalSpec& s, const T* ua_, const T* ub_, const T* p_, const T& duration)
      : spec(s),
        ua(ua_),
        ub(ub_),
        p(p_),
        h(duration / double(s.intervals)),
        nz(s.nx + (s.lagrange && !s.lagrange->empty() ? 1 : 0)),
        u(s.nu),
        xdot(s.nx) {}

  void rhs(double tau, const T* z, T* dz) {
    const T t = h * double(spec.interval + tau);
    for (int i = 0; i < spec.nu; ++i) u[i] = spec.piecewise_linear ? T(ua[i] * (1 - tau) + ub[i] * tau) : ua[i];
    (*spec.dynamics)(t, z, u.data(), p, xdot.data());
    for (int i = 0; i < spec.nx; ++i) dz[i] = h * xdot[i];
    if (nz > spec.nx) {
      T l;
      (*spec.lagrange)(t, z, u.data(), p, &l);
      dz[spec.nx] = h * l;
    }
  }
};

/// One RK step of size dtau from tau: z_new = z + dtau Σ b_i K_i and, for
/// embedded pairs, the error estimate dtau Σ e_i K_i (values only).
template <typename T>
void rk_step(IntervalOde<T>& ode, const Tableau& tb, double tau, double dtau, const std::vector<T>& z,
             std::vector<std::vector<T>>& K, std::vector<T>& ztmp, std::vector<T>& znew, std::vector<double>* err) {
  const int nz = ode.nz;
  for (int i = 0; i < tb.s; ++i) {
    for (int r = 0; r < nz; ++r) {
      T acc = z[r];
      for (int j = 0; j < i; ++j)
        if (tb.a[i][j] != 0) acc += (dtau * tb.a[i][j]) * K[j][r];
      ztmp[r] = acc;
    }
    ode.rhs(tau + tb.c[i] * dtau, ztmp.data(), K[i].data());
  }
  for (int r = 0; r < nz; ++r) {
    T acc = z[r];
    for (int i = 0; i < tb.s; ++i)
      if (tb.b[i] != 0) acc += (dtau * tb.b[i]) * K[i][r];
    znew[r] = acc;
    if (err) {
      double e = 0;
      for (int i = 0; i < tb.s; ++i) e += dtau * tb.e[i] * scalar_value(K[i][r]);
      (*err)[r] = e;
    }
  }
}

/// The largest magnitude in a scalar: its value, and for a Jet also its
/// derivative parts (the Newton iterations of an implicit step must converge
/// in both for the sensitivities to be those of the scheme).
inline double magnitude(double v) { return std::abs(v); }
inline double magnitude(const Jet& v) { return std::max(std::abs(v.a), v.v.cwiseAbs().maxCoeff()); }
template <typename T>
double magnitude(const T& v) {
  return std::abs(scalar_value(v));
}

/// One SDIRK2 step of size dtau from tau (see IntegratorMethod::SDIRK2).
/// `dode` is the same interval's right-hand side in double (for the Newton
/// matrix). False if a stage's Newton iteration does not converge.
template <typename T>
bool sdirk2_step(IntervalOde<T>& ode, IntervalOde<double>& dode, double tau, double dtau, std::vector<T>& z) {
  const int nz = ode.nz;
  const double g = 1.0 - std::sqrt(0.5);
  // Newton matrix (I − dtau·γ·J)⁻¹, J = ∂F/∂z by forward differences at (tau, z).
  Eigen::VectorXd zd(nz), f0(nz), f1(nz);
  for (int r = 0; r < nz; ++r) zd[r] = scalar_value(z[r]);
  dode.rhs(tau, zd.data(), f0.data());
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(nz, nz);
  for (int c = 0; c < nz; ++c) {
    const double dz = 1e-7 * std::max(1.0, std::abs(zd[c]));
    Eigen::VectorXd zp = zd;
    zp[c] += dz;
    dode.rhs(tau, zp.data(), f1.data());
    M.col(c) -= (dtau * g / dz) * (f1 - f0);
  }
  if (!M.allFinite()) return false;
  const Eigen::MatrixXd Minv = M.partialPivLu().inverse();
  const double a[2][2] = {{g, 0}, {1 - g, g}}, c[2] = {g, 1};
  std::vector<std::vector<T>> K(2, std::vector<T>(nz));
  std::vector<T> base(nz), y(nz), F(nz), G(nz);
  for (int i = 0; i < 2; ++i) {
    for (int r = 0; r < nz; ++r) {
      base[r] = z[r];
      for (int j = 0; j < i; ++j) base[r] += (dtau * a[i][j]) * K[j][r];
      K[i][r] = i == 0 ? T(f0[r]) : K[0][r];
    }
    bool converged = false;
    for (int it = 0; it < 12 && !converged; ++it) {
      for (int r = 0; r < nz; ++r) y[r] = base[r] + (dtau * g) * K[i][r];
      ode.rhs(tau + c[i] * dtau, y.data(), F.data());
      for (int r = 0; r < nz; ++r) G[r] = F[r] - K[i][r];
      double step = 0, size = 0;
      for (int r = 0; r < nz; ++r) {
        T d = Minv(r, 0) * G[0];
        for (int q = 1; q < nz; ++q) d += Minv(r, q) * G[q];
        K[i][r] += d;
        step = std::max(step, magnitude(d));
        size = std::max(size, magnitude(K[i][r]));
      }
      if (!std::isfinite(step)) return false;
      converged = step <= 1e-10 * (1 + size);
    }
    if (!converged) return false;
  }
  for (int r = 0; r < nz; ++r) z[r] += dtau * ((1 - g) * K[0][r] + g * K[1][r]);
  return true;
}

/// Value and Jacobian (dim × (nx + nu + np + 1), columns x | u | p | t,
/// row-major) of a node function at one point: its analytic Jacobian if it
/// has one, else kJetSize-direction Jet passes.
void node_jacobian(const NodeFunction& fn, int nx, int nu, int np, double t, const double* x, const double* u,
                   const double* p, double* out, std::vector<double>& J) {
  const int dim = fn.dim(), nin = nx + nu + np + 1;
  J.assign(static_cast<size_t>(dim) * nin, 0.0);
  if (fn.has_jacobian()) {
    fn.jacobian(t, x, u, p, np, out, J.data());
    return;
  }
  std::vector<Jet> in(nin), res(dim);
  for (int c0 = 0; c0 < nin; c0 += kJetSize) {
    for (int c = 0; c < nin; ++c) {
      const double v = c < nx ? x[c] : c < nx + nu ? u[c - nx] : c < nx + nu + np ? p[c - nx - nu] : t;
      in[c] = Jet(v);
      if (c >= c0 && c < c0 + kJetSize) in[c].v[c - c0] = 1.0;
    }
    fn(in[nin - 1], in.data(), in.data() + nx, np ? in.data() + nx + nu : nullptr, res.data());
    for (int r = 0; r < dim; ++r) {
      out[r] = res[r].a;
      for (int c = c0; c < std::min(nin, c0 + kJetSize); ++c) J[static_cast<size_t>(r) * nin + c] = res[r].v[c - c0];
    }
  }
}

/// Sensitivities of a fixed-step RK interval by the chain rule through each
/// stage, with the right-hand side's Jacobians (node_jacobian): the same
/// discrete derivatives as the Jet run of integrate_with_sensitivities
/// ("internal numerical differentiation"), at the cost of one Jacobian of f
/// per stage instead of ncols/kJetSize Jet passes. Rows of Z: z = [x; q];
/// columns: [x0 | u_a | u_b | p | T].
bool sensitivities_by_jacobians(const IntervalSpec& spec, const IntegratorOptions& opt, const double* x0,
                                const double* ua, const double* ub, const double* p, double duration,
                                bool with_duration, IntervalResult& out) {
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int nx = spec.nx, nu = spec.nu, np = spec.np, ncols = out.ncols;
  const bool quad = spec.lagrange && !spec.lagrange->empty();
  const int nz = nx + (quad ? 1 : 0), nin = nx + nu + np + 1;
  const int cub = nx + nu, cp = nx + nu + (spec.piecewise_linear ? nu : 0), cT = with_duration ? ncols - 1 : -1;
  const Tableau& tb = tableau(opt.method);
  const double h = duration / spec.intervals, dtau = 1.0 / opt.substeps;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz), zi(nz), u(nu), f(nx), l(1);
  Mat Z = Mat::Zero(nz, ncols), Zi(nz, ncols), D(nin, ncols);  // D: d(x, u, p, t)/d columns at a stage
  for (int i = 0; i < nx; ++i) z[i] = x0[i], Z(i, i) = 1.0;
  std::vector<Eigen::VectorXd> K(tb.s, Eigen::VectorXd(nz));
  std::vector<Mat> dK(tb.s, Mat(nz, ncols));
  std::vector<double> F, G;
  for (int n = 0; n < opt.substeps; ++n) {
    for (int i = 0; i < tb.s; ++i) {
      const double tau = (n + tb.c[i]) * dtau;
      zi = z, Zi = Z;
      for (int j = 0; j < i; ++j)
        if (tb.a[i][j] != 0) zi += (dtau * tb.a[i][j]) * K[j], Zi += (dtau * tb.a[i][j]) * dK[j];
      D.setZero();
      D.topRows(nx) = Zi.topRows(nx);
      for (int k = 0; k < nu; ++k) {
        u[k] = spec.piecewise_linear ? ua[k] * (1 - tau) + ub[k] * tau : ua[k];
        D(nx + k, nx + k) = spec.piecewise_linear ? 1 - tau : 1.0;
        if (spec.piecewise_linear) D(nx + k, cub + k) = tau;
      }
      for (int k = 0; k < np; ++k) D(nx + nu + k, cp + k) = 1.0;
      if (cT >= 0) D(nin - 1, cT) = (spec.interval + tau) / spec.intervals;  // t = h (k + τ), h = T/N
      const double t = h * (spec.interval + tau);
      node_jacobian(*spec.dynamics, nx, nu, np, t, zi.data(), u.data(), p, f.data(), F);
      K[i].head(nx) = h * f;
      dK[i].topRows(nx).noalias() = h * Eigen::Map<const Mat>(F.data(), nx, nin) * D;
      if (quad) {
        node_jacobian(*spec.lagrange, nx, nu, np, t, zi.data(), u.data(), p, l.data(), G);
        K[i][nx] = h * l[0];
        dK[i].row(nx).noalias() = h * Eigen::Map<const Mat>(G.data(), 1, nin) * D;
      }
      if (cT >= 0) dK[i].col(cT) += K[i] / duration;  // ∂h/∂T = 1/N: K = h·(…)
    }
    for (int i = 0; i < tb.s; ++i)
      if (tb.b[i] != 0) z += (dtau * tb.b[i]) * K[i], Z += (dtau * tb.b[i]) * dK[i];
    if (!z.allFinite()) return false;
  }
  for (int r = 0; r < nx; ++r) {
    out.x1[r] = z[r];
    for (int c = 0; c < ncols; ++c) out.dx1[static_cast<size_t>(r) * ncols + c] = Z(r, c);
  }
  out.q = quad ? z[nx] : 0.0;
  for (int c = 0; c < ncols && quad; ++c) out.dq[c] = Z(nx, c);
  return Z.allFinite();
}

/// SDIRK2 in double with exact stage Jacobians (node_jacobian): the stage
/// equations K = F(τ_i, base + dtau·γ·K), F = h·[f; l], solved by Newton
/// with a Jacobian refreshed whenever the iteration contracts slowly, and
/// differentiated at the solution ((I − dtau·γ·∂F/∂z) dK = ∂F/∂(inputs)·D).
struct Sdirk2 {
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  static constexpr double kGamma = 0.29289321881345248;  // 1 − √2/2
  /// A stage residual |K − F| this small (relative to |K|) is rounding: the
  /// stage is solved (a damped step could not reduce it further).
  static constexpr double kResidualFloor = 1e-11;
  const IntervalSpec& spec;
  const double *ua, *ub, *p;
  double h;
  int nx, nu, np, nz, nin;
  bool quad;
  Eigen::VectorXd u, f, l;
  std::vector<double> Fj, Gj;
  Mat JF;  ///< nz × nin: h·∂[f; l]/∂(x, u, p, t) at the last Jacobian point

  Sdirk2(const IntervalSpec& s, const double* ua_, const double* ub_, const double* p_, double duration)
      : spec(s), ua(ua_), ub(ub_), p(p_), h(duration / s.intervals), nx(s.nx), nu(s.nu), np(s.np) {
    quad = spec.lagrange && !spec.lagrange->empty();
    nz = nx + (quad ? 1 : 0);
    nin = nx + nu + np + 1;
    u.resize(nu);
    f.resize(nx);
    l.resize(1);
    JF = Mat::Zero(nz, nin);
  }
  double time(double tau) const { return h * (spec.interval + tau); }
  void controls(double tau) {
    for (int k = 0; k < nu; ++k) u[k] = spec.piecewise_linear ? ua[k] * (1 - tau) + ub[k] * tau : ua[k];
  }
  void value(double tau, const Eigen::VectorXd& y, Eigen::VectorXd& F) {
    controls(tau);
    (*spec.dynamics)(time(tau), y.data(), u.data(), p, f.data());
    F.head(nx) = h * f;
    if (quad) {
      (*spec.lagrange)(time(tau), y.data(), u.data(), p, l.data());
      F[nx] = h * l[0];
    }
  }
  /// JF and F at (τ, y).
  void jacobian(double tau, const Eigen::VectorXd& y, Eigen::VectorXd& F) {
    controls(tau);
    node_jacobian(*spec.dynamics, nx, nu, np, time(tau), y.data(), u.data(), p, f.data(), Fj);
    JF.topRows(nx) = h * Eigen::Map<const Mat>(Fj.data(), nx, nin);
    F.head(nx) = h * f;
    if (quad) {
      node_jacobian(*spec.lagrange, nx, nu, np, time(tau), y.data(), u.data(), p, l.data(), Gj);
      JF.row(nx) = h * Eigen::Map<const Mat>(Gj.data(), 1, nin);
      F[nx] = h * l[0];
    }
  }
  /// Newton matrix I − dtau·γ·∂F/∂z from JF (the quadrature does not feed back).
  Eigen::PartialPivLU<Eigen::MatrixXd> newton_matrix(double dtau) const {
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(nz, nz);
    M.leftCols(nx) -= (dtau * kGamma) * JF.leftCols(nx);
    return M.partialPivLu();
  }
  /// Solves stage K in place (K holds the start guess). Damped Newton: a
  /// step that does not reduce the residual K − F is halved (trial points of
  /// the NLP can be far from the motion the guess was made for); the Newton
  /// matrix starts from the last Jacobian (JF, of an earlier stage) and is
  /// refreshed at the current point whenever the residual falls by less than
  /// 4× per step. With `jacobian_at_solution` JF is left at the solution
  /// (the sensitivities need it exactly; the values take it too, so that both
  /// runs take the same Newton steps and succeed or fail together).
  bool solve_stage(double tau, const Eigen::VectorXd& base, double dtau, Eigen::VectorXd& K,
                   bool jacobian_at_solution) {
    Eigen::VectorXd y = base + (dtau * kGamma) * K, F(nz), Kt(nz), Ft(nz);
    if (have_jacobian) {
      value(tau, y, F);
    } else {
      jacobian(tau, y, F);
      have_jacobian = true;
    }
    if (!F.allFinite()) return false;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu = newton_matrix(dtau);
    Eigen::VectorXd r = F - K;
    double rn = r.cwiseAbs().maxCoeff();
    bool fresh = false;  // JF is at the current point
    for (int it = 0; it < 40; ++it) {
      if (rn <= kResidualFloor * (1 + K.cwiseAbs().maxCoeff())) {  // at the rounding floor: solved
        if (jacobian_at_solution && !fresh) jacobian(tau, y, F);
        return F.allFinite();
      }
      const Eigen::VectorXd d = lu.solve(r);
      if (!d.allFinite()) return false;
      double lambda = 1, rtn = std::numeric_limits<double>::infinity();
      for (int ls = 0; ls < 10; ++ls, lambda *= 0.5) {
        Kt = K + lambda * d;
        y = base + (dtau * kGamma) * Kt;
        value(tau, y, Ft);
        rtn = (Ft - Kt).cwiseAbs().maxCoeff();
        if (std::isfinite(rtn) && (rtn < rn || rtn <= kResidualFloor * (1 + Kt.cwiseAbs().maxCoeff()))) break;
      }
      if (!std::isfinite(rtn) || !(rtn < rn || rtn <= kResidualFloor * (1 + Kt.cwiseAbs().maxCoeff()))) {
        if (fresh) return false;
        y = base + (dtau * kGamma) * K;  // a stale Newton matrix: retry from here with a fresh one
        jacobian(tau, y, F);
        lu = newton_matrix(dtau);
        fresh = true;
        r = F - K;
        rn = r.cwiseAbs().maxCoeff();
        continue;
      }
      K = Kt;
      F = Ft;
      const bool done = lambda * d.cwiseAbs().maxCoeff() <= 1e-11 * (1 + K.cwiseAbs().maxCoeff());
      if (done) {
        if (jacobian_at_solution) jacobian(tau, y, F);
        return F.allFinite();
      }
      fresh = false;
      if (rtn > 0.25 * rn) {  // slow: the Jacobian at the new point
        jacobian(tau, y, F);
        lu = newton_matrix(dtau);
        fresh = true;
      }
      r = F - K;
      rn = r.cwiseAbs().maxCoeff();
    }
    return false;
  }
  bool have_jacobian = false;
};

/// Values of an SDIRK2 interval (double).
bool sdirk2_values(const IntervalSpec& spec, const IntegratorOptions& opt, const double* x0, const double* ua,
                   const double* ub, const double* p, double duration, double* x1, double& q) {
  Sdirk2 s(spec, ua, ub ? ub : ua, p, duration);
  const double dtau = 1.0 / opt.substeps, g = Sdirk2::kGamma;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(s.nz), K0(s.nz), K1(s.nz), F(s.nz);
  for (int i = 0; i < spec.nx; ++i) z[i] = x0[i];
  for (int n = 0; n < opt.substeps; ++n) {
    const double tau = n * dtau;
    s.value(tau, z, F);
    K0 = F;
    if (!s.solve_stage(tau + g * dtau, z, dtau, K0, true)) return false;
    K1 = K0;
    const Eigen::VectorXd base1 = z + (dtau * (1 - g)) * K0;
    if (!s.solve_stage(tau + dtau, base1, dtau, K1, true)) return false;
    z += dtau * ((1 - g) * K0 + g * K1);
  }
  for (int i = 0; i < spec.nx; ++i) x1[i] = z[i];
  q = s.quad ? z[spec.nx] : 0.0;
  return z.allFinite();
}

/// Values and sensitivities of an SDIRK2 interval (columns as sensitivities_by_jacobians).
bool sdirk2_sensitivities(const IntervalSpec& spec, const IntegratorOptions& opt, const double* x0, const double* ua,
                          const double* ub, const double* p, double duration, bool with_duration, IntervalResult& out) {
  using Mat = Sdirk2::Mat;
  Sdirk2 s(spec, ua, ub ? ub : ua, p, duration);
  const int nx = spec.nx, nu = spec.nu, np = spec.np, ncols = out.ncols, nz = s.nz, nin = s.nin;
  const int cub = nx + nu, cp = nx + nu + (spec.piecewise_linear ? nu : 0), cT = with_duration ? ncols - 1 : -1;
  const double dtau = 1.0 / opt.substeps, g = Sdirk2::kGamma;
  const double a[2][2] = {{g, 0}, {1 - g, g}}, c[2] = {g, 1}, b[2] = {1 - g, g};
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz), F(nz), base(nz);
  Mat Z = Mat::Zero(nz, ncols), Zb(nz, ncols), D(nin, ncols);
  for (int i = 0; i < nx; ++i) z[i] = x0[i], Z(i, i) = 1.0;
  std::array<Eigen::VectorXd, 2> K{Eigen::VectorXd(nz), Eigen::VectorXd(nz)};
  std::array<Mat, 2> dK{Mat(nz, ncols), Mat(nz, ncols)};
  for (int n = 0; n < opt.substeps; ++n) {
    for (int i = 0; i < 2; ++i) {
      const double tau = (n + c[i]) * dtau;
      base = z, Zb = Z;
      for (int j = 0; j < i; ++j) base += (dtau * a[i][j]) * K[j], Zb += (dtau * a[i][j]) * dK[j];
      if (i == 0)
        s.value(n * dtau, z, K[0]);
      else
        K[1] = K[0];
      if (!s.solve_stage(tau, base, dtau, K[i], true)) return false;
      // d(inputs of f)/d columns at the stage, without the implicit γ·dK term.
      D.setZero();
      D.topRows(nx) = Zb.topRows(nx);
      for (int k = 0; k < nu; ++k) {
        D(nx + k, nx + k) = spec.piecewise_linear ? 1 - tau : 1.0;
        if (spec.piecewise_linear) D(nx + k, cub + k) = tau;
      }
      for (int k = 0; k < np; ++k) D(nx + nu + k, cp + k) = 1.0;
      if (cT >= 0) D(nin - 1, cT) = (spec.interval + tau) / spec.intervals;
      Mat R = s.JF * D;
      if (cT >= 0) R.col(cT) += K[i] / duration;  // ∂h/∂T = 1/N: K = h·(…)
      dK[i] = s.newton_matrix(dtau).solve(Eigen::MatrixXd(R));
    }
    for (int i = 0; i < 2; ++i) z += (dtau * b[i]) * K[i], Z += (dtau * b[i]) * dK[i];
    if (!z.allFinite()) return false;
  }
  for (int r = 0; r < nx; ++r) {
    out.x1[r] = z[r];
    for (int col = 0; col < ncols; ++col) out.dx1[static_cast<size_t>(r) * ncols + col] = Z(r, col);
  }
  out.q = s.quad ? z[nx] : 0.0;
  for (int col = 0; col < ncols && s.quad; ++col) out.dq[col] = Z(nx, col);
  return Z.allFinite();
}

}  // namespace

std::string IntegratorOptions::validate() const {
  if (substeps < 1) return "integrator.substeps must be >= 1 (got " + std::to_string(substeps) + ")";
  if (method == IntegratorMethod::RKF45) {
    if (!(rtol > 0) || !(atol > 0)) return "integrator.rtol and integrator.atol must be > 0 for RKF45";
    if (max_steps < 1) return "integrator.max_steps must be >= 1";
  }
  return "";
}

template <typename T>
bool integrate_interval(const IntervalSpec& spec, const IntegratorOptions& opt, const T* x0, const T* ua, const T* ub,
                        const T* p, const T& duration, T* x1, T& q) {
  IntervalOde<T> ode(spec, ua, ub, p, duration);
  const Tableau& tb = tableau(opt.method);
  const int nz = ode.nz;
  std::vector<T> z(nz), znew(nz), ztmp(nz);
  std::vector<std::vector<T>> K(tb.s, std::vector<T>(nz));
  for (int i = 0; i < spec.nx; ++i) z[i] = x0[i];
  if (nz > spec.nx) z[spec.nx] = T(0);

  if constexpr (std::is_same_v<T, double>)
    if (opt.method == IntegratorMethod::SDIRK2) return sdirk2_values(spec, opt, x0, ua, ub, p, duration, x1, q);
  if (opt.method == IntegratorMethod::SDIRK2) {
    std::vector<double> uad(spec.nu), ubd(spec.nu), pd(spec.np);
    for (int i = 0; i < spec.nu; ++i) {
      uad[i] = scalar_value(ua[i]);
      ubd[i] = ub ? scalar_value(ub[i]) : uad[i];
    }
    for (int i = 0; i < spec.np; ++i) pd[i] = scalar_value(p[i]);
    IntervalOde<double> dode(spec, uad.data(), ubd.data(), spec.np ? pd.data() : nullptr, scalar_value(duration));
    const double dtau = 1.0 / opt.substeps;
    for (int n = 0; n < opt.substeps; ++n)
      if (!sdirk2_step(ode, dode, n * dtau, dtau, z)) return false;
  } else if (opt.method != IntegratorMethod::RKF45) {
    const double dtau = 1.0 / opt.substeps;
    for (int n = 0; n < opt.substeps; ++n) {
      rk_step(ode, tb, n * dtau, dtau, z, K, ztmp, znew, nullptr);
      z.swap(znew);
    }
  } else {
    // Standard step-size control (Hairer, Nørsett & Wanner, "Solving ODEs I",
    // sec. II.4): accept if the scaled max-norm error is <= 1, next step
    // h·min(5, max(0.2, 0.9·err^(-1/5))).
    std::vector<double> err(nz);
    double tau = 0, dtau = 1.0 / opt.substeps;
    int steps = 0;
    while (tau < 1.0) {
      if (++steps > opt.max_steps) return false;
      const bool last = tau + dtau >= 1.0 - 1e-14;
      const double step = last ? 1.0 - tau : dtau;
      rk_step(ode, tb, tau, step, z, K, ztmp, znew, &err);
      double en = 0;
      for (int r = 0; r < nz; ++r) {
        const double sc = opt.atol + opt.rtol * std::max(std::abs(scalar_value(z[r])), std::abs(scalar_value(znew[r])));
        en = std::max(en, std::abs(err[r]) / sc);
      }
      if (!std::isfinite(en)) return false;
      const double factor = en == 0 ? 5.0 : std::min(5.0, std::max(0.2, 0.9 * std::pow(en, -0.2)));
      if (en <= 1.0) {
        z.swap(znew);
        tau = last ? 1.0 : tau + step;
      }
      dtau = step * factor;
    }
  }
  for (int i = 0; i < spec.nx; ++i) {
    x1[i] = z[i];
    if (!std::isfinite(scalar_value(z[i]))) return false;
  }
  q = nz > spec.nx ? z[spec.nx] : T(0);
  return std::isfinite(scalar_value(q));
}

template bool integrate_interval<double>(const IntervalSpec&, const IntegratorOptions&, const double*, const double*,
                                         const double*, const double*, const double&, double*, double&);
template bool integrate_interval<Jet2>(const IntervalSpec&, const IntegratorOptions&, const Jet2*, const Jet2*,
                                       const Jet2*, const Jet2*, const Jet2&, Jet2*, Jet2&);
template bool integrate_interval<Jet>(const IntervalSpec&, const IntegratorOptions&, const Jet*, const Jet*, const Jet*,
                                      const Jet*, const Jet&, Jet*, Jet&);

bool integrate_with_sensitivities(const IntervalSpec& spec, const IntegratorOptions& opt, const double* x0,
                                  const double* ua, const double* ub, const double* p, double duration,
                                  bool with_duration, IntervalResult& out) {
  const int nx = spec.nx, nu = spec.nu, np = spec.np;
  const int nub = spec.piecewise_linear ? nu : 0;
  const int ncols = nx + nu + nub + np + (with_duration ? 1 : 0);
  out.ncols = ncols;
  out.x1.assign(nx, 0.0);
  out.dx1.assign(static_cast<size_t>(nx) * ncols, 0.0);
  out.dq.assign(ncols, 0.0);
  if (opt.method == IntegratorMethod::SDIRK2)
    return sdirk2_sensitivities(spec, opt, x0, ua, ub, p, duration, with_duration, out);
  if (spec.dynamics->has_jacobian() && opt.method != IntegratorMethod::RKF45)
    return sensitivities_by_jacobians(spec, opt, x0, ua, ub, p, duration, with_duration, out);

  std::vector<Jet> xj(nx), uaj(nu), ubj(nu), pj(np), x1j(nx);
  Jet Tj, qj;
  // Column c of the input vector [x0 | ua | ub | p | T] seeded with direction d.
  auto seed = [&](int c0) {
    auto set = [&](Jet& j, double value, int col) {
      j = Jet(value);
      if (col >= c0 && col < c0 + kJetSize) j.v[col - c0] = 1.0;
    };
    int col = 0;
    for (int i = 0; i < nx; ++i) set(xj[i], x0[i], col++);
    for (int i = 0; i < nu; ++i) set(uaj[i], ua[i], col++);
    for (int i = 0; i < nu; ++i) {
      if (nub)
        set(ubj[i], ub[i], col++);
      else
        ubj[i] = Jet(ub ? ub[i] : ua[i]);
    }
    for (int i = 0; i < np; ++i) set(pj[i], p[i], col++);
    if (with_duration)
      set(Tj, duration, col++);
    else
      Tj = Jet(duration);
  };
  for (int c0 = 0; c0 < ncols; c0 += kJetSize) {
    seed(c0);
    if (!integrate_interval<Jet>(spec, opt, xj.data(), uaj.data(), ubj.data(), np ? pj.data() : nullptr, Tj, x1j.data(),
                                 qj))
      return false;
    const int nd = std::min(kJetSize, ncols - c0);
    for (int r = 0; r < nx; ++r)
      for (int d = 0; d < nd; ++d) out.dx1[static_cast<size_t>(r) * ncols + c0 + d] = x1j[r].v[d];
    for (int d = 0; d < nd; ++d) out.dq[c0 + d] = qj.v[d];
  }
  for (int r = 0; r < nx; ++r) out.x1[r] = x1j[r].a;
  out.q = qj.a;
  return true;
}

bool integrate_hessian(const IntervalSpec& spec, const IntegratorOptions& opt, const double* x0, const double* ua,
                       const double* ub, const double* p, double duration, bool with_duration, const double* wx,
                       double wq, std::vector<double>& H) {
  const int nx = spec.nx, nu = spec.nu, np = spec.np;
  const int nub = spec.piecewise_linear ? nu : 0;
  const int ncols = nx + nu + nub + np + (with_duration ? 1 : 0);
  H.assign(static_cast<size_t>(ncols) * ncols, 0.0);
  // Input values in column order; ub of piecewise-constant controls is ua.
  std::vector<double> w;
  w.insert(w.end(), x0, x0 + nx);
  w.insert(w.end(), ua, ua + nu);
  w.insert(w.end(), ub, ub + nub);
  if (np) w.insert(w.end(), p, p + np);
  w.push_back(duration);
  std::vector<Jet2> wj(w.size()), x1(nx);
  Jet2 q;
  // Inner directions = columns A0.., outer = columns B0..; B0 >= A0 suffices by symmetry.
  for (int A0 = 0; A0 < ncols; A0 += kJetSize)
    for (int B0 = A0; B0 < ncols; B0 += kJetSize) {
      for (int i = 0; i < static_cast<int>(w.size()); ++i) {
        const int col = i < ncols ? i : -1;  // the last input (T) is a column only if with_duration
        const int c = (i == static_cast<int>(w.size()) - 1) ? (with_duration ? ncols - 1 : -1) : col;
        wj[i] = Jet2(w[i]);
        if (c >= A0 && c < A0 + kJetSize) wj[i].a.v[c - A0] = 1.0;
        if (c >= B0 && c < B0 + kJetSize) wj[i].v[c - B0] = Jet(1.0);
      }
      const Jet2* ubj = nub ? wj.data() + nx + nu : wj.data() + nx;
      if (!integrate_interval<Jet2>(spec, opt, wj.data(), wj.data() + nx, ubj, np ? wj.data() + nx + nu + nub : nullptr,
                                    wj.back(), x1.data(), q))
        return false;
      const int na = std::min(kJetSize, ncols - A0), nb = std::min(kJetSize, ncols - B0);
      for (int b = 0; b < nb; ++b)
        for (int a = 0; a < na; ++a) {
          double h = wq * q.v[b].v[a];
          for (int r = 0; r < nx; ++r) h += wx[r] * x1[r].v[b].v[a];
          H[static_cast<size_t>(A0 + a) * ncols + B0 + b] = h;
          H[static_cast<size_t>(B0 + b) * ncols + A0 + a] = h;
        }
    }
  return true;
}

}  // namespace bodytwin::ocp
