#include "ocp/exoskeleton.hpp"

#include <algorithm>
#include <cmath>

#include "model/error.hpp"

namespace bodytwin::ocp {

namespace {

template <typename F>
void for_each_value(Exoskeleton& exo, F f) {
  for (auto& s : exo.segments) {
    f(s.name + ".attachment_x", s.attachment[0]);
    f(s.name + ".attachment_y", s.attachment[1]);
    f(s.name + ".attachment_z", s.attachment[2]);
  }
  for (auto& sp : exo.springs) {
    f(sp.name + ".stiffness", sp.stiffness);
    f(sp.name + ".rest_angle", sp.rest_angle);
    f(sp.name + ".preload", sp.preload);
    f(sp.name + ".damping", sp.damping);
  }
}

}  // namespace

int Exoskeleton::add_to_problem(Problem& problem) {
  int count = 0;
  for_each_value(*this, [&](const std::string& name, DesignValue& v) {
    if (!v.optimise) {
      v.index = -1;
      return;
    }
    if (problem.p_lower.size() != problem.parameter_names.size()) {
      problem.p_lower.resize(problem.parameter_names.size(), -kInf);
      problem.p_upper.resize(problem.parameter_names.size(), kInf);
    }
    // NLP scale: a quarter of the bound range (a stiffness in [0, 400] N·m/rad
    // and an angle in [-2, 2] rad then both move by O(1) in IPOPT's variables).
    problem.parameter_scale.resize(problem.parameter_names.size(), 1.0);
    const double range = v.upper - v.lower;
    problem.parameter_scale.push_back(std::isfinite(range) && range > 0 ? range / 4 : std::max(1.0, std::abs(v.value)));
    v.index = problem.np();
    problem.parameter_names.push_back(name);
    problem.p_lower.push_back(v.lower);
    problem.p_upper.push_back(v.upper);
    ++count;
  });
  for (auto& a : actuators) {
    a.control = problem.nu();
    problem.control_names.push_back(a.name + "_torque");
  }
  return count;
}

std::vector<std::pair<std::string, const DesignValue*>> Exoskeleton::design_values() const {
  std::vector<std::pair<std::string, const DesignValue*>> out;
  for_each_value(const_cast<Exoskeleton&>(*this),
                 [&](const std::string& name, DesignValue& v) { out.emplace_back(name, &v); });
  return out;
}

void Exoskeleton::validate(const Model& human) const {
  const int n = human.nv();
  auto has_segment = [&](int body) {
    for (const auto& s : segments)
      if (s.body == body) return true;
    return false;
  };
  for (const auto& s : segments) {
    if (s.body < 0 || s.body >= n)
      throw ModelError("exoskeleton '" + name + "': segment '" + s.name + "' is not attached to a body of the model");
    if (!(s.mass >= 0)) throw ModelError("exoskeleton '" + name + "': segment '" + s.name + "' has a negative mass");
  }
  auto check_dofs = [&](const std::string& part, const std::vector<int>& dofs, int body) {
    if (dofs.empty()) throw ModelError("exoskeleton '" + name + "': '" + part + "' spans no DoF");
    for (int i : dofs)
      if (i < 0 || i >= n) throw ModelError("exoskeleton '" + name + "': '" + part + "' spans a DoF outside the model");
    if (!has_segment(body))
      throw ModelError("exoskeleton '" + name + "': '" + part +
                       "' acts on a body without an exo segment; add the segment it pushes on");
  };
  for (const auto& sp : springs) {
    check_dofs(sp.name, sp.dofs, sp.body);
    if (!sp.stiffness.optimise && sp.stiffness.value < 0)
      throw ModelError("exoskeleton '" + name + "': spring '" + sp.name + "' has a negative stiffness");
  }
  for (const auto& a : actuators) {
    check_dofs(a.name, a.dofs, a.body);
    if (!(a.torque_max > 0))
      throw ModelError("exoskeleton '" + name + "': actuator '" + a.name + "' needs torque_max > 0");
  }
}

std::vector<Vec6<double>> interaction_wrenches(const Exoskeleton& exo, const Model& human, const DataTpl<double>& data,
                                               const double* p, const double* u, const VecX<double>& q,
                                               const VecX<double>& qd) {
  std::vector<Vec6<double>> out;
  for (const auto& s : exo.segments) {
    const int b = s.body;
    const SpatialInertia<double> Is = segment_inertia(s, p);
    const Transform<double>& X = data.X_0[b];  // world -> body
    Vec6<double> g = Vec6<double>::Zero();
    g.tail<3>() = X.E * human.gravity;
    const Vec6<double>& v = data.v[b];
    // Force the human exerts on the segment (body frame, about the body
    // origin): Newton–Euler of a rigid body in a gravity field (RBDA eq. 2.92).
    const Vec6<double> f_body = Is * (data.a[b] - g) + cross_force(v, Vec6<double>(Is * v));
    out.push_back(-X.apply_transpose_force(f_body));
  }
  auto credit = [&](int body, const std::vector<int>& dofs, double torque) {
    for (size_t k = 0; k < exo.segments.size(); ++k)
      if (exo.segments[k].body == body) {
        const int last = dofs.back();
        const Vec3<double> axis_world = data.X_0[last].E.transpose() * human.axis[last];
        out[k].head<3>() += torque * axis_world;
        return;
      }
  };
  for (const auto& sp : exo.springs)
    credit(sp.body, sp.dofs, spring_torque(sp, p, span_sum<double>(sp.dofs, q), span_sum<double>(sp.dofs, qd)));
  for (const auto& a : exo.actuators) credit(a.body, a.dofs, u[a.control]);
  return out;
}

Vec6<double> wrench_about(const Vec6<double>& w, const Eigen::Vector3d& point) {
  Vec6<double> out = w;
  out.head<3>() -= point.cross(Eigen::Vector3d(w.tail<3>()));
  return out;
}

Eigen::Vector3d attachment_position(const ExoSegment& s, const DataTpl<double>& data, const double* p) {
  const Eigen::Vector3d r(s.attachment[0].get(p), s.attachment[1].get(p), s.attachment[2].get(p));
  return data.X_0[s.body].point_from_local(r);
}

}  // namespace bodytwin::ocp
