#include "ocp/reduced_model.hpp"

#include <set>

#include "core/error.hpp"
#include "model/kinematics.hpp"

namespace bodytwin::ocp {

Eigen::Vector3d ReducedModel::point_in_anchor(int full_body, const Eigen::Vector3d& p) const {
  if (full_body < 0 || full_body >= static_cast<int>(anchor.size()) || anchor[full_body] < 0)
    throw ModelError("reduced model: body " + std::to_string(full_body) +
                     " was removed or welded to the world; attach to a moving body");
  return X_from_anchor[full_body].point_from_local(p);
}

ReducedModel reduce_model(const Model& full, const ReduceOptions& options) {
  const int n = full.nv();
  std::set<int> keep;
  for (const auto& name : options.keep) keep.insert(full.require_dof(name));
  for (const auto& [name, value] : options.locked_values) {
    const int i = full.require_dof(name);
    if (keep.count(i)) throw ModelError("reduce model: DoF '" + name + "' is both kept and locked; choose one");
  }
  ReducedModel out;
  out.anchor.assign(n, -1);
  out.X_from_anchor.assign(n, Transform<double>());
  out.removed.assign(n, false);
  for (const auto& name : options.remove_bodies) out.removed[full.require_body(name)] = true;

  Model& m = out.model;
  m.name = full.name + "_reduced";
  m.root_link = full.root_link;
  m.gravity = full.gravity;
  // Inertia of every full body (with its merged frames) in its anchor's frame.
  std::vector<SpatialInertia<double>> merged;
  for (int i = 0; i < n; ++i) {
    const int p = full.parent[i];
    if (p >= 0 && out.removed[p]) out.removed[i] = true;
    if (out.removed[i]) {
      if (keep.count(i))
        throw ModelError("reduce model: kept DoF '" + full.dof_name[i] + "' lies in a removed subtree");
      continue;
    }
    const int anchor_p = p >= 0 ? out.anchor[p] : -1;
    const Transform<double> X_p = p >= 0 ? out.X_from_anchor[p] : Transform<double>();  // anchor -> parent
    if (keep.count(i)) {
      const int b =
          m.add_body(anchor_p, full.X_tree[i] * X_p, full.joint_type[i], full.axis[i], SpatialInertia<double>(),
                     full.body_name[i], full.dof_name[i], full.q_min[i], full.q_max[i]);
      m.qd_max[b] = full.qd_max[i];
      m.tau_max[b] = full.tau_max[i];
      merged.push_back(full.I[i]);
      out.anchor[i] = b;
      out.X_from_anchor[i] = Transform<double>();
    } else {
      auto it = options.locked_values.find(full.dof_name[i]);
      const double qi = it == options.locked_values.end() ? 0.0 : it->second;
      out.anchor[i] = anchor_p;
      out.X_from_anchor[i] = joint_transform(full, i, qi) * full.X_tree[i] * X_p;
      if (anchor_p >= 0) merged[anchor_p] += full.I[i].expressed_in_parent(out.X_from_anchor[i]);
    }
  }
  for (int b = 0; b < m.nv(); ++b) m.body_inertia[b] = merged[b];
  m.update_inertias();
  for (const auto& mk : full.markers)
    if (mk.body >= 0 && out.anchor[mk.body] >= 0)
      m.add_marker(mk.name, out.anchor[mk.body], out.point_in_anchor(mk.body, mk.position));
  for (const auto& seg : full.segments)
    if (seg.body >= 0 && out.anchor[seg.body] >= 0) m.segments.push_back(Segment{seg.name, out.anchor[seg.body]});
  m.validate();
  return out;
}

}  // namespace bodytwin::ocp
