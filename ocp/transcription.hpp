#pragma once
/// \file
/// The NLP that direct multiple shooting makes of a Problem: variable layout,
/// bounds, names, the exact sparse Jacobian structure and evaluation of the
/// objective, constraints and their derivatives. Used by solve() (ocp/solver.hpp);
/// public so tests can check derivatives of the whole NLP.
///
/// Variables z (in this order):
///   states   x_{s,k}, k = 0..N_s, per stage      (nx each)
///   controls u nodes (piecewise linear: per node, the first node of a stage
///            shared with the previous stage's last when continue_controls;
///            piecewise constant: one per interval)  (nu each)
///   parameters p (np), then the free stage durations T_s.
/// Constraints g, lower <= g <= upper, in this order:
///   continuity  F(x_{s,k}, u, p, T_s) - x_{s,k+1} = 0    per interval
///   transition  x_{s+1,0} - Φ_s(T_s, x_{s,N}, u, p) = 0  per stage boundary
///   path        per stage, per path constraint, per node
///   point, link constraints as listed in the problem.
/// Jacobian: dense blocks per constraint block (columns = the variables the
/// block depends on) plus the ±identity of the continuity/transition targets.

#include <string>
#include <utility>
#include <vector>

#include "ocp/integrator.hpp"
#include "ocp/problem.hpp"

namespace bodytwin::ocp {

class Transcription {
 public:
  Transcription(const Problem& problem, const IntegratorOptions& integrator);

  int n() const { return n_; }  ///< number of variables
  int m() const { return m_; }  ///< number of constraints
  const Problem& problem() const { return pb_; }

  // --- layout ---
  int x_index(int stage, int node) const;  ///< first of nx; node -1 = last
  /// First of nu: the control value used at the node (piecewise constant: the
  /// value of interval min(node, N-1)).
  int u_index(int stage, int node) const;
  int p_index() const { return p0_; }
  int duration_index(int stage) const { return T_[stage]; }  ///< -1 if fixed
  double duration(const double* z, int stage) const;
  int node_count(int stage) const { return pb_.stages[stage].intervals + 1; }

  const std::vector<std::string>& variable_names() const { return var_names_; }
  const std::vector<std::string>& constraint_names() const { return con_names_; }
  void bounds(std::vector<double>& zl, std::vector<double>& zu, std::vector<double>& gl, std::vector<double>& gu) const;
  /// Scale factors in IPOPT's convention (scaled = factor · value).
  void scaling(std::vector<double>& z_factor, std::vector<double>& g_factor) const;

  // --- evaluation (false: an integration failed or a value was not finite) ---
  bool eval(const double* z, double& f, double* g);
  /// Gradient of f and the Jacobian values (jacobian_structure order). With
  /// `element_objective` (element_objective_size() values) also each
  /// element's own share of grad f, w.r.t. its columns (see element_first_order).
  bool eval_derivatives(const double* z, double* grad_f, double* jac_values, double* element_objective = nullptr);

  int nnz_jacobian() const { return nnz_jac_; }
  void jacobian_structure(int* rows, int* cols) const;

  /// Gauss–Newton Hessian Σ J_rᵀ J_r of the node residuals (lower triangle).
  int nnz_hessian() const { return static_cast<int>(hess_entries_.size()); }
  void hessian_structure(int* rows, int* cols) const;
  bool eval_gauss_newton(const double* z, double factor, double* values);

  /// Element functions of the Lagrangian σ f + λᵀ g (its partially separable
  /// structure, Griewank & Toint 1982): every nonlinear constraint block
  /// (continuity with its Lagrange integral, transition, path, point, link) and
  /// every Mayer and residual term depends on a few variables only, so the
  /// Hessian is a sum of small dense blocks, which eval_exact_hessian fills one by one.
  int element_count() const { return static_cast<int>(elements_.size()); }
  const std::vector<int>& element_columns(int e) const { return elements_[e].cols; }

  /// Where element e's first derivatives are after eval_derivatives: its
  /// constraint rows' dense Jacobian (row-major, rows × columns) in the
  /// Jacobian values, and its share of grad f in `element_objective`. The
  /// gradient of the element's part of σ f + λᵀ g is then
  /// Jᵀ λ[row0 .. row0+rows) + σ · objective share.
  struct ElementFirstOrder {
    int jac0 = -1;  ///< first Jacobian value, -1: no constraint rows
    int row0 = 0, rows = 0;
    int objective0 = -1;  ///< first value in element_objective, -1: no objective share
  };
  ElementFirstOrder element_first_order(int e) const;
  /// cols² (row-major) indices of element e's entries in the exact Hessian
  /// values (exact_hessian_structure), -1 above the diagonal.
  const std::vector<int>& element_hessian_entries(int e) const { return elements_[e].entry; }
  int element_objective_size() const { return element_objective_size_; }

  /// Exact Hessian of σ f + λᵀ g (lower triangle, row >= col) by second-order
  /// AD (ocp/jet2.hpp) of every element; needs Problem::first_without_second_order()
  /// to be empty. Pattern: the union of the elements' columns².
  int nnz_exact_hessian() const { return static_cast<int>(exact_entries_.size()); }
  void exact_hessian_structure(int* rows, int* cols) const;
  bool eval_exact_hessian(const double* z, double sigma, const double* lambda, double* values) const;

  /// Controls at node k of stage s as used by the ODE (for results output).
  std::vector<double> control_at(const double* z, int stage, int node) const;

 private:
  enum class Kind { Continuity, Transition, Path, Point, Link };
  struct Block {
    Block(Kind k, int s, int n, int it) : kind(k), stage(s), node(n), item(it) {}
    Kind kind;
    int stage = 0, node = 0, item = 0;  // item: path/point/link index
    int row0 = 0, dim = 0;
    std::vector<int> cols;                     // dense part columns
    std::vector<std::pair<int, double>> diag;  // (first column, coefficient) of ±I parts
    int jac0 = 0;                              // offset of this block's values
  };
  struct Element {
    int block = -1;          // constraint block whose rows belong to it, or -1 (objective only)
    std::vector<int> cols;   // variables it depends on
    int mayer_stage = -1;    // objective only: Mayer term of this stage, or
    int residual = -1;       // the residual term residuals_[residual]
    std::vector<int> entry;  // cols²: index into the exact Hessian values, -1 above the diagonal
    int objective0 = -1;     // offset of its grad-f share in element_objective, -1 if none
  };
  struct Residual {
    int stage, node;
    std::vector<int> cols;
    std::vector<int> hess;  // cols² entries: index into hess values or -1
  };

  std::vector<int> node_cols(int stage, int node) const;
  double dt_dT(int stage, int node) const;
  /// f at a node: value (dim) and Jacobian w.r.t. node_cols (dim × cols), row-major.
  void node_eval(const NodeFunction& fn, const double* z, int stage, int node, double* val,
                 std::vector<double>* jac) const;
  IntervalSpec interval_spec(int stage, int k) const;
  void interval_inputs(const double* z, int stage, int k, const double*& x0, const double*& ua,
                       const double*& ub) const;
  bool eval_link(const Block& b, const double* z, double* val, std::vector<double>* jac) const;
  void build_exact_hessian_pattern();
  // The constructor's steps, in order (each fills the members its name says).
  void layout_variables();            ///< x0_, unode_, p0_, T_, n_, var_names_
  void add_constraint_blocks();       ///< blocks_, con_names_, m_, nnz_jac_ (the documented row order)
  void build_gauss_newton_pattern();  ///< residuals_, hess_entries_
  void collect_elements();            ///< elements_: the functions whose derivatives the Hessian needs
  /// Σ_r weights[r] ∇² fn_r at a node, w.r.t. node_cols (nc × nc, row-major).
  void node_hessian(const NodeFunction& fn, const double* z, int stage, int node, const double* weights,
                    std::vector<double>& H) const;

  const Problem& pb_;
  IntegratorOptions integ_;
  /// integ_, or SDIRK2 for a stiff stage (Stage::stiff).
  IntegratorOptions stage_integrator(int s) const;
  int nx_, nu_, np_;
  int n_ = 0, m_ = 0, nnz_jac_ = 0, p0_ = 0;
  std::vector<int> x0_;                  // per stage: index of x_{s,0}
  std::vector<std::vector<int>> unode_;  // per stage: control index per node (or interval)
  std::vector<int> T_;
  std::vector<Block> blocks_;
  std::vector<Residual> residuals_;
  std::vector<std::pair<int, int>> hess_entries_;
  std::vector<Element> elements_;
  std::vector<int> block_element_;  // per constraint block: its element, -1 if none
  int element_objective_size_ = 0;
  std::vector<std::pair<int, int>> exact_entries_;
  std::vector<std::string> var_names_, con_names_;
  std::vector<double> zero_;  // nu zeros / padding
};

struct SolverOptions;
struct Solution;
/// Fills sol.stages, parameters, objective, summary.objective and
/// constraint_violation, and the diagnosis, from sol.z and the multipliers.
void extract_solution(Transcription& tr, const SolverOptions& opt, Solution& sol);

}  // namespace bodytwin::ocp
