#pragma once
/// \file
/// Description of a multi-stage optimal-control problem for direct multiple
/// shooting (Bock & Plitt 1984; the formulation of MUSCOD-II).
///
/// The horizon is a sequence of stages s = 0..S-1. Stage s has its own ODE
/// ẋ = f_s(t, x, u, p), its own number N_s of shooting intervals and a fixed or
/// free duration T_s, split into N_s equal intervals of length h = T_s / N_s.
/// All stages share the differential states x (nx), controls u (nu) and the
/// global parameters p (np: design values, identified constants). Time `t`
/// passed to user functions is stage-local: t ∈ [0, T_s].
///
/// Discretisation (see ocp/README.md for the NLP it becomes):
/// - states: one free vector per node (N_s + 1 per stage); continuity
///   x_{k+1} = F(x_k, u, p, T_s) is an NLP constraint (the shooting gap);
/// - controls: piecewise linear between node values, continuous across
///   intervals and (unless `Stage::continue_controls` is false) across stage
///   boundaries; or piecewise constant, one value per interval;
/// - stage boundaries: x_{s+1,0} = Φ_s(T_s, x_{s,N}, u, p) (identity if no
///   `transition` is given), e.g. an impact map at heel strike.
///
/// Objective: Σ_s [ ∫ L_s dt + M_s(T_s, x_{s,N}, u, p) + ½ Σ_nodes |r_s|² ].
/// Constraints: variable bounds (states, controls, parameters, durations),
/// path constraints at every node of a stage, point constraints at chosen
/// nodes (initial, final, interior) and link constraints between two nodes
/// (periodicity). All user functions: see ocp/function.hpp.

#include <limits>
#include <string>
#include <vector>

#include "ocp/function.hpp"

namespace bodytwin::ocp {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A vector-valued constraint lower <= g <= upper (use kInf for one-sided,
/// lower == upper for equalities). Component i is reported as "name[i]".
struct PathConstraint {
  std::string name;
  NodeFunction g;
  std::vector<double> lower, upper;  ///< size g.dim()
  /// Typical magnitude of each component for scaling (empty = 1): IPOPT sees g / scale.
  std::vector<double> scale = {};
  /// false: not enforced at the stage's node 0. For a constraint the previous
  /// stage already enforces at its last node, which is the same state and
  /// (with continue_controls) the same control: the duplicated rows would make
  /// the constraint Jacobian rank-deficient (LICQ fails where they are active).
  bool at_first_node = true;
};

/// A constraint at one node: `stage`, `node` (0..N_s, or -1 for the last).
/// Initial conditions are {0, 0}, final ones {S-1, -1}.
struct PointConstraint {
  std::string name;
  int stage = 0;
  int node = 0;
  NodeFunction g;
  std::vector<double> lower, upper;
  std::vector<double> scale = {};  ///< typical magnitudes (empty = 1), as PathConstraint::scale
};

/// lower <= g(x_a, x_b, p) <= upper between two different nodes, e.g.
/// periodicity x_b - x_a = 0 between the first and the last node.
struct LinkConstraint {
  std::string name;
  int stage_a = 0, node_a = 0;
  int stage_b = 0, node_b = -1;
  LinkFunction g;
  std::vector<double> lower, upper;
  std::vector<double> scale = {};  ///< typical magnitudes (empty = 1), as PathConstraint::scale
};

/// Bounds on the state vector at one node (overrides the stage's x bounds
/// there, component by component where the given bound is tighter).
struct NodeBounds {
  int stage = 0;
  int node = 0;                      ///< -1 = last node of the stage
  std::vector<double> lower, upper;  ///< size nx; ±kInf = free
};

struct Stage {
  std::string name;            ///< used in reports and the results CSV
  NodeFunction dynamics;       ///< ẋ = f(t, x, u, p), dim nx [state units / s]
  int intervals = 20;          ///< number of shooting intervals N_s (>= 1)
  double duration = 1.0;       ///< T_s [s]: the value if fixed, the initial guess if free
  bool free_duration = false;  ///< T_s becomes an NLP variable
  double duration_min = 1e-3;  ///< [s] bounds of a free duration
  double duration_max = kInf;
  /// The stage's dynamics are stiff (a fast decaying mode, e.g. a light body
  /// between strong muscles, whose force–velocity slope acts as damping):
  /// an explicit fixed-step method (IntegratorOptions::method Euler, RK2,
  /// RK4) is replaced here by the L-stable SDIRK2 with the same sub-steps
  /// (explicit RK4 is stable only for |λ|·h < 2.78). RKF45 is kept.
  bool stiff = false;

  NodeFunction lagrange;             ///< dim 1: integrand of ∫ L dt (integrated with the ODE)
  NodeFunction mayer;                ///< dim 1: M(T_s, x_N, u_N, p) at the stage end (t = T_s)
  NodeFunction residual;             ///< least-squares residuals r at every node: adds ½|r|²
  std::vector<PathConstraint> path;  ///< enforced at every node 0..N_s of this stage

  /// Φ: dim nx, x at the start of the next stage = Φ(T_s, x_N, u_N, p).
  /// Empty means continuity (identity). Unused for the last stage.
  NodeFunction transition;
  /// If false, the stage's first control node is its own variable (controls may
  /// jump at the stage start); if true (default) it is the previous stage's last.
  bool continue_controls = true;

  /// Extra columns of the results CSV (e.g. constraint or contact forces):
  /// evaluated with double only, dim == output_names.size().
  NodeFunction outputs;
  std::vector<std::string> output_names;

  std::vector<double> x_lower, x_upper;  ///< state bounds at every node (empty = free)
  std::vector<double> u_lower, u_upper;  ///< control bounds (empty = free)
};

enum class ControlInterpolation { PiecewiseLinear, PiecewiseConstant };

struct Problem {
  std::vector<std::string> state_names;      ///< nx names (units in the name help reports)
  std::vector<std::string> control_names;    ///< nu names
  std::vector<std::string> parameter_names;  ///< np names
  std::vector<Stage> stages;

  ControlInterpolation controls = ControlInterpolation::PiecewiseLinear;

  std::vector<double> p_lower, p_upper;  ///< parameter bounds (empty = free)
  std::vector<NodeBounds> node_bounds;   ///< e.g. fixed initial and final states
  std::vector<PointConstraint> point_constraints;
  std::vector<LinkConstraint> link_constraints;

  /// Typical magnitudes used for scaling (empty = 1): the NLP works with
  /// value / scale, and shooting gaps are divided by the state scale.
  std::vector<double> state_scale, control_scale, parameter_scale;
  double objective_scale = 1.0;  ///< the NLP minimises objective / objective_scale

  int nx() const { return static_cast<int>(state_names.size()); }
  int nu() const { return static_cast<int>(control_names.size()); }
  int np() const { return static_cast<int>(parameter_names.size()); }

  /// Fixes the state at (stage, node) to `values` (node -1 = last).
  void fix_state(int stage, int node, const std::vector<double>& values);
  /// Bounds the state at (stage, node).
  void bound_state(int stage, int node, const std::vector<double>& lower, const std::vector<double>& upper);

  /// Throws InputError naming the stage/constraint and the inconsistent size
  /// or value. Called by solve().
  void validate() const;
  /// True if every objective term is a least-squares residual (Gauss–Newton usable).
  bool least_squares_only() const;
  /// Empty if every user function can be evaluated with Jet2 (built with
  /// SecondOrder, as HessianApproximation::Exact needs), else the name of the
  /// first one that cannot, e.g. "stage 0 'move' lagrange".
  std::string first_without_second_order() const;
};

}  // namespace bodytwin::ocp
