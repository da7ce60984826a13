#pragma once
/// \file
/// A Hessian of the multiple-shooting Lagrangian that exploits its structure
/// with first derivatives only: one dense quasi-Newton block per element of
/// the partially separable Lagrangian (Transcription::element_count: each
/// shooting interval's continuity block in (x_k, u_k, u_{k+1}, p, T), each
/// path, point, link, Mayer and residual term), each updated with its own
/// gradient differences — the partitioned, high-rank update of MUSCOD-II's
/// multiple shooting (Bock & Plitt 1984; Leineweber et al. 2003), for
/// partially separable functions in general Griewank & Toint (1982).
///
/// Per element e with columns c_e, after a step from z⁻ to z with the
/// current multipliers λ and objective factor σ:
///   s = z[c_e] − z⁻[c_e]
///   y = (J_e(z) − J_e(z⁻))ᵀ λ_e + σ (∇f_e(z) − ∇f_e(z⁻))
/// (the element's Lagrangian gradient difference at fixed multipliers). Its
/// block takes the symmetric rank-one update B ← B + v vᵀ / vᵀs, v = y − B s,
/// skipped when |vᵀs| < 10⁻⁸ ‖s‖ ‖v‖ (Conn, Gould & Toint 1991) or when B
/// already meets the secant condition (‖v‖ ≤ 10⁻¹² ‖y‖). SR1 keeps
/// the negative curvature that the constraints of a multibody model have; so
/// that IPOPT needs no inertia correction for it, the Hessian handed over is
/// each block's positive semidefinite part (eigenvalues below 0 set to 0), a
/// block-wise convexification as in blockSQP (Janka, Kirches, Sager &
/// Wächter 2016). Blocks start at zero, so linear elements never add
/// curvature. The sum Σ_e B_e⁺ fills Transcription::exact_hessian_structure.
///
/// Cost per IPOPT iteration: no function evaluation of its own (the
/// Jacobian IPOPT asked for at the point is reused), one rank-one update and
/// one symmetric eigendecomposition per block.
///
/// Measured (bench/results/ocp_solves.md): the 12-DoF effort-integral squat
/// converges where L-BFGS stalls; the 4-state cart-pole swing-up from a zero
/// guess takes ten times L-BFGS's iterations. Choose it per problem.

#include <Eigen/Core>
#include <vector>

#include "ocp/transcription.hpp"

namespace bodytwin::ocp {

class BlockSr1 {
 public:
  explicit BlockSr1(const Transcription& transcription);

  /// Takes the step to z (with the Jacobian values and element objective
  /// shares of Transcription::eval_derivatives at z), updates every block,
  /// and writes Σ B_e⁺ (lower triangle, exact_hessian_structure order) to
  /// `values`. A call at the last point (new multipliers only) updates nothing.
  void update(const double* z, double sigma, const double* lambda, const double* jacobian,
              const double* element_objective, double* values);

  int updates() const { return updates_; }  ///< block updates made
  int skipped() const { return skipped_; }  ///< block updates skipped (no step, or |vᵀs| too small)

  /// One SR1 update of B with step s and gradient difference y; false if skipped.
  static bool update_block(Eigen::MatrixXd& B, const Eigen::VectorXd& s, const Eigen::VectorXd& y);
  /// The positive semidefinite part of symmetric B (its eigenvalues below 0 set to 0).
  static Eigen::MatrixXd positive_part(const Eigen::MatrixXd& B);

 private:
  struct Element {
    std::vector<int> cols;
    Transcription::ElementFirstOrder at;
    Eigen::MatrixXd B;
    Eigen::VectorXd z;    ///< columns at the last point
    Eigen::MatrixXd J;    ///< constraint Jacobian (rows × cols) at the last point
    Eigen::VectorXd obj;  ///< objective share at the last point
  };
  Eigen::VectorXd gradient_difference(const Element& e, double sigma, const double* lambda, const Eigen::MatrixXd& J,
                                      const Eigen::VectorXd& obj) const;

  const Transcription& tr_;
  std::vector<Element> elements_;
  std::vector<double> last_z_;
  int updates_ = 0, skipped_ = 0;
};

}  // namespace bodytwin::ocp
