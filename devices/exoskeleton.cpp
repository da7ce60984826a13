#include "devices/exoskeleton.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "core/error.hpp"

namespace bodytwin::devices {

namespace {

template <typename F>
void for_each_value(Exoskeleton& exo, F f) {
  for (auto& s : exo.segments) {
    f(s.name + ".attachment_x", s.attachment[0]);
    f(s.name + ".attachment_y", s.attachment[1]);
    f(s.name + ".attachment_z", s.attachment[2]);
  }
  for (auto& sp : exo.springs) {
    const std::string& part = sp.group.empty() ? sp.name : sp.group;
    f(part + ".stiffness", sp.stiffness);
    f(part + ".rest_angle", sp.rest_angle);
    f(part + ".preload", sp.preload);
    f(part + ".damping", sp.damping);
  }
  for (auto& c : exo.cuffs) {
    f(c.name + ".stiffness", c.stiffness);
    f(c.name + ".damping", c.damping);
    f(c.name + ".rotational_stiffness", c.rotational_stiffness);
    f(c.name + ".rotational_damping", c.rotational_damping);
  }
}

}  // namespace

int segment_carrier(const Exoskeleton& exo, size_t k) {
  for (const auto& c : exo.cuffs)
    if (c.segment == static_cast<int>(k) && c.dofs[2] >= 0) return c.dofs[2];
  return exo.segments[k].body;
}

int add_cuff_dofs(Exoskeleton& exo, Model& model) {
  exo.validate(model);
  const int before = model.nv();
  for (auto& c : exo.cuffs) {
    if (c.dofs[0] >= 0) throw ModelError("exoskeleton '" + exo.name + "': cuff '" + c.name + "' already has its DoFs");
    const ExoSegment& s = exo.segments[c.segment];
    const Vec3<double> at(s.attachment[0].value, s.attachment[1].value, s.attachment[2].value);
    const SpatialInertia<double> none;
    c.dofs[0] = model.add_body(s.body, Transform<double>::translation(at), JointType::Prismatic, Vec3<double>::UnitX(),
                               none, c.name + "_dx", c.name + "_dx");
    c.dofs[1] = model.add_body(c.dofs[0], Transform<double>(), JointType::Prismatic, Vec3<double>::UnitZ(), none,
                               c.name + "_dz", c.name + "_dz");
    c.dofs[2] = model.add_body(c.dofs[1], Transform<double>(), JointType::Revolute, Vec3<double>::UnitY(), none,
                               c.name + "_dtheta", c.name + "_dtheta");
  }
  return model.nv() - before;
}

int Exoskeleton::add_to_problem(Problem& problem) {
  int count = 0;
  for_each_value(
      *this, [&](const std::string& name, DesignValue& v) { count += ocp::add_design_parameter(problem, name, v); });
  for (auto& a : actuators) {
    a.control = problem.nu();
    problem.control_names.push_back(a.name + "_torque");
  }
  return count;
}

std::vector<std::pair<std::string, const DesignValue*>> Exoskeleton::design_values() const {
  std::vector<std::pair<std::string, const DesignValue*>> out;
  for_each_value(const_cast<Exoskeleton&>(*this), [&](const std::string& name, DesignValue& v) {
    for (const auto& [seen, value] : out)
      if (seen == name) return;  // a value the part's group shares
    out.emplace_back(name, &v);
  });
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
  auto check_segments = [&](const std::string& part, int segment, int reaction) {
    for (int k : {segment, reaction})
      if (k < -1 || k >= static_cast<int>(segments.size()))
        throw ModelError("exoskeleton '" + name + "': '" + part + "' names a segment the device does not have");
  };
  for (const auto& sp : springs) {
    check_dofs(sp.name, sp.dofs, sp.body);
    check_segments(sp.name, sp.segment, sp.reaction_segment);
    if (!sp.stiffness.optimise && sp.stiffness.value < 0)
      throw ModelError("exoskeleton '" + name + "': spring '" + sp.name + "' has a negative stiffness");
  }
  for (const auto& a : actuators) {
    check_dofs(a.name, a.dofs, a.body);
    check_segments(a.name, a.segment, a.reaction_segment);
    if (!(a.torque_max > 0))
      throw ModelError("exoskeleton '" + name + "': actuator '" + a.name + "' needs torque_max > 0");
  }
  std::vector<int> cuffed(segments.size(), 0);
  for (const auto& c : cuffs) {
    const std::string what = "exoskeleton '" + name + "': cuff '" + c.name + "' ";
    if (c.segment < 0 || c.segment >= static_cast<int>(segments.size()))
      throw ModelError(what + "names no segment of the exoskeleton");
    const ExoSegment& s = segments[c.segment];
    if (++cuffed[c.segment] > 1) throw ModelError(what + "is the second cuff of segment '" + s.name + "'; give one");
    for (const auto& a : s.attachment)
      if (a.optimise) throw ModelError(what + "needs a fixed attachment of segment '" + s.name + "'");
    // The cuff's bodies carry only the segment: without mass or stiffness its DoFs are singular or drift.
    if (!(s.mass > 0) || !(s.inertia_com(1, 1) > 0))
      throw ModelError(what + "needs segment '" + s.name + "' to have mass and inertia about y > 0");
    if (!(c.stiffness.least() > 0) || !(c.rotational_stiffness.least() > 0))
      throw ModelError(what + "needs stiffness and rotational_stiffness > 0 (lower bounds too, if optimised)");
    if (c.damping.least() < 0 || c.rotational_damping.least() < 0) throw ModelError(what + "has a negative damping");
    for (int i : c.dofs)
      if (i >= n) throw ModelError(what + "has DoFs outside the model; validate against the extended model");
  }
}

std::vector<Vec6<double>> interaction_wrenches(const Exoskeleton& exo, const Model& human, const DataTpl<double>& data,
                                               const double* p, const double* u, const VecX<double>& q,
                                               const VecX<double>& qd) {
  std::vector<Vec6<double>> out;
  for (size_t k = 0; k < exo.segments.size(); ++k) {
    const ExoSegment& s = exo.segments[k];
    const int b = segment_carrier(exo, k);  // the segment moves with this body
    const SpatialInertia<double> Is =
        b == s.body ? segment_inertia(s, p) : SpatialInertia<double>::from_com(s.mass, s.com, s.inertia_com);
    const Transform<double>& X = data.X_0[b];  // world -> body
    Vec6<double> g = Vec6<double>::Zero();
    g.tail<3>() = X.E * human.gravity;
    const Vec6<double>& v = data.v[b];
    // Force the human exerts on the segment (body frame, about the body
    // origin): Newton–Euler of a rigid body in a gravity field (RBDA eq. 2.92).
    const Vec6<double> f_body = Is * (data.a[b] - g) + cross_force(v, Vec6<double>(Is * v));
    out.push_back(-X.apply_transpose_force(f_body));
  }
  auto credit = [&](int body, int segment, int reaction, const std::vector<int>& dofs, double torque) {
    if (segment < 0)
      for (size_t k = 0; k < exo.segments.size() && segment < 0; ++k)
        if (exo.segments[k].body == body) segment = static_cast<int>(k);
    const int last = dofs.back();
    const Vec3<double> moment = torque * (data.X_0[last].E.transpose() * human.axis[last]);
    if (segment >= 0) out[segment].head<3>() += moment;
    if (reaction >= 0) out[reaction].head<3>() -= moment;
  };
  for (const auto& sp : exo.springs)
    credit(sp.body, sp.segment, sp.reaction_segment, sp.dofs,
           spring_torque(sp, p, span_sum<double>(sp.dofs, q), span_sum<double>(sp.dofs, qd)));
  for (const auto& a : exo.actuators) credit(a.body, a.segment, a.reaction_segment, a.dofs, u[a.control]);
  return out;
}

ocp::PathConstraint actuator_power_limits(const Exoskeleton& exo, int rate_offset) {
  std::vector<std::pair<std::vector<int>, int>> limited;  // (spanned DoFs, control) by value: the task copies exo
  ocp::PathConstraint c;
  for (const auto& a : exo.actuators)
    if (std::isfinite(a.power_max)) {
      limited.emplace_back(a.dofs, a.control);
      c.lower.push_back(-a.power_max);
      c.upper.push_back(a.power_max);
      c.scale.push_back(a.power_max);
    }
  if (limited.empty()) return c;
  c.name = "motor power limits";
  c.g = ocp::NodeFunction(static_cast<int>(limited.size()),
                          [limited, rate_offset](const auto&, const auto* x, const auto* u, const auto*, auto* g) {
                            using T = std::decay_t<decltype(*x)>;
                            for (size_t k = 0; k < limited.size(); ++k) {
                              T rate(0);
                              for (int i : limited[k].first) rate += x[rate_offset + i];
                              g[k] = u[limited[k].second] * rate;
                            }
                          });
  return c;
}

void actuator_control_bounds(const Exoskeleton& exo, std::vector<double>& lower, std::vector<double>& upper) {
  for (const auto& a : exo.actuators) {
    lower.at(a.control) = -a.torque_max;
    upper.at(a.control) = a.torque_max;
  }
}

Exoskeleton Exoskeleton::engaged(const std::vector<int>& on_ground) const {
  Exoskeleton out = *this;
  out.springs.clear();
  for (const auto& sp : springs)
    if (sp.clutch_body < 0 || std::find(on_ground.begin(), on_ground.end(), sp.clutch_body) != on_ground.end())
      out.springs.push_back(sp);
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

}  // namespace bodytwin::devices
