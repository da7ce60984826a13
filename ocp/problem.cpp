#include "ocp/problem.hpp"

#include <cmath>

#include "core/error.hpp"

namespace bodytwin::ocp {
namespace {

std::string stage_label(const Problem& pb, int s) {
  return "stage " + std::to_string(s) + (pb.stages[s].name.empty() ? "" : " '" + pb.stages[s].name + "'");
}

void check_size(const std::vector<double>& v, int n, bool allow_empty, const std::string& what) {
  if (v.empty() && allow_empty) return;
  if (static_cast<int>(v.size()) != n)
    throw InputError("ocp problem: " + what + " has " + std::to_string(v.size()) + " values, expected " +
                     std::to_string(n));
}

void check_bounds(const std::vector<double>& lo, const std::vector<double>& hi, int n, bool allow_empty,
                  const std::string& what) {
  check_size(lo, n, allow_empty, what + " lower bounds");
  check_size(hi, n, allow_empty, what + " upper bounds");
  if (lo.empty() || hi.empty()) return;
  for (int i = 0; i < n; ++i)
    if (std::isnan(lo[i]) || std::isnan(hi[i]) || lo[i] > hi[i])
      throw InputError("ocp problem: " + what + " component " + std::to_string(i) +
                       " has lower bound > upper bound (or NaN); fix the bounds");
}

void check_function(const NodeFunction& f, int dim, const std::string& what) {
  if (f.empty()) return;
  if (f.dim() != dim)
    throw InputError("ocp problem: " + what + " has dimension " + std::to_string(f.dim()) + ", expected " +
                     std::to_string(dim));
}

void check_node(const Problem& pb, int stage, int node, const std::string& what) {
  if (stage < 0 || stage >= static_cast<int>(pb.stages.size()))
    throw InputError("ocp problem: " + what + " refers to stage " + std::to_string(stage) + " but there are " +
                     std::to_string(pb.stages.size()) + " stages");
  if (node < -1 || node > pb.stages[stage].intervals)
    throw InputError("ocp problem: " + what + " refers to node " + std::to_string(node) + " of " +
                     stage_label(pb, stage) + ", which has nodes 0.." + std::to_string(pb.stages[stage].intervals) +
                     " (or -1 for the last)");
}

void check_scale(const std::vector<double>& s, int n, const std::string& what) {
  check_size(s, n, true, what);
  for (double v : s)
    if (!(v > 0) || !std::isfinite(v)) throw InputError("ocp problem: every " + what + " must be positive and finite");
}

}  // namespace

void Problem::fix_state(int stage, int node, const std::vector<double>& values) {
  node_bounds.push_back({stage, node, values, values});
}

void Problem::bound_state(int stage, int node, const std::vector<double>& lower, const std::vector<double>& upper) {
  node_bounds.push_back({stage, node, lower, upper});
}

void Problem::validate() const {
  const int n_x = nx(), n_u = nu(), n_p = np();
  if (n_x < 1) throw InputError("ocp problem: no states; set state_names (one name per state)");
  if (stages.empty()) throw InputError("ocp problem: no stages; add at least one Stage");
  for (int s = 0; s < static_cast<int>(stages.size()); ++s) {
    const Stage& st = stages[s];
    const std::string L = stage_label(*this, s);
    if (st.dynamics.empty()) throw InputError("ocp problem: " + L + " has no dynamics; set Stage::dynamics");
    check_function(st.dynamics, n_x, L + " dynamics");
    if (st.intervals < 1) throw InputError("ocp problem: " + L + " needs intervals >= 1");
    if (!(st.duration > 0) || !std::isfinite(st.duration))
      throw InputError("ocp problem: " + L + " duration must be positive and finite (got " +
                       std::to_string(st.duration) + " s)");
    if (st.free_duration && !(st.duration_min > 0 && st.duration_min <= st.duration_max))
      throw InputError("ocp problem: " + L + " needs 0 < duration_min <= duration_max for a free duration");
    check_function(st.lagrange, 1, L + " lagrange term");
    check_function(st.mayer, 1, L + " mayer term");
    if (!st.residual.empty() && st.residual.dim() < 1)
      throw InputError("ocp problem: " + L + " residual must have dimension >= 1");
    if (s + 1 < static_cast<int>(stages.size())) check_function(st.transition, n_x, L + " transition");
    if (!st.outputs.empty()) check_function(st.outputs, static_cast<int>(st.output_names.size()), L + " outputs");
    check_bounds(st.x_lower, st.x_upper, n_x, true, L + " state");
    check_bounds(st.u_lower, st.u_upper, n_u, true, L + " control");
    for (const PathConstraint& pc : st.path) {
      const std::string what = L + " path constraint '" + pc.name + "'";
      if (pc.g.empty() || pc.g.dim() < 1) throw InputError("ocp problem: " + what + " has no function");
      check_bounds(pc.lower, pc.upper, pc.g.dim(), false, what);
      check_scale(pc.scale, pc.g.dim(), what + " scale");
    }
  }
  check_bounds(p_lower, p_upper, n_p, true, "parameter");
  for (const NodeBounds& nb : node_bounds) {
    const std::string what = "state bounds at stage " + std::to_string(nb.stage) + " node " + std::to_string(nb.node);
    check_node(*this, nb.stage, nb.node, what);
    check_bounds(nb.lower, nb.upper, n_x, false, what);
  }
  for (const PointConstraint& pc : point_constraints) {
    const std::string what = "point constraint '" + pc.name + "'";
    check_node(*this, pc.stage, pc.node, what);
    if (pc.g.empty() || pc.g.dim() < 1) throw InputError("ocp problem: " + what + " has no function");
    check_bounds(pc.lower, pc.upper, pc.g.dim(), false, what);
    check_scale(pc.scale, pc.g.dim(), what + " scale");
  }
  for (const LinkConstraint& lc : link_constraints) {
    const std::string what = "link constraint '" + lc.name + "'";
    check_node(*this, lc.stage_a, lc.node_a, what);
    check_node(*this, lc.stage_b, lc.node_b, what);
    auto resolve = [&](int s, int k) { return k < 0 ? stages[s].intervals : k; };
    if (lc.stage_a == lc.stage_b && resolve(lc.stage_a, lc.node_a) == resolve(lc.stage_b, lc.node_b))
      throw InputError("ocp problem: " + what + " links a node with itself; use a point constraint");
    if (lc.g.empty() || lc.g.dim() < 1) throw InputError("ocp problem: " + what + " has no function");
    check_bounds(lc.lower, lc.upper, lc.g.dim(), false, what);
    check_scale(lc.scale, lc.g.dim(), what + " scale");
  }
  check_scale(state_scale, n_x, "state_scale");
  check_scale(control_scale, n_u, "control_scale");
  check_scale(parameter_scale, n_p, "parameter_scale");
  if (!(objective_scale > 0) || !std::isfinite(objective_scale))
    throw InputError("ocp problem: objective_scale must be positive and finite");
}

bool Problem::least_squares_only() const {
  bool any = false;
  for (const Stage& st : stages) {
    if (!st.lagrange.empty() || !st.mayer.empty()) return false;
    any = any || !st.residual.empty();
  }
  return any;
}

std::string Problem::first_without_second_order() const {
  auto lacks = [](const NodeFunction& f) { return !f.empty() && !f.second_order(); };
  for (int s = 0; s < static_cast<int>(stages.size()); ++s) {
    const Stage& st = stages[s];
    const std::string where = stage_label(*this, s) + " ";
    if (lacks(st.dynamics)) return where + "dynamics";
    if (lacks(st.lagrange)) return where + "lagrange";
    if (lacks(st.mayer)) return where + "mayer";
    if (lacks(st.residual)) return where + "residual";
    if (s + 1 < static_cast<int>(stages.size()) && lacks(st.transition)) return where + "transition";
    for (const PathConstraint& c : st.path)
      if (lacks(c.g)) return where + "path constraint '" + c.name + "'";
  }
  for (const PointConstraint& c : point_constraints)
    if (lacks(c.g)) return "point constraint '" + c.name + "'";
  for (const LinkConstraint& c : link_constraints)
    if (!c.g.empty() && !c.g.second_order()) return "link constraint '" + c.name + "'";
  return "";
}

}  // namespace bodytwin::ocp
