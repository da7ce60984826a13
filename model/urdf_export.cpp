// URDF export with tinyxml; see urdf.hpp for the mapping.
#include <tinyxml.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "model/urdf.hpp"

namespace bodytwin {

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
  // R = Rz(y) Ry(p) Rx(r); pitch from R(2,0), with the gimbal-lock branch.
  const double sp = -R(2, 0);
  double roll, pitch, yaw;
  if (std::abs(sp) < 1.0 - 1e-12) {
    pitch = std::asin(sp);
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    pitch = sp > 0 ? M_PI / 2 : -M_PI / 2;
    roll = 0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw);
}

Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

namespace {

std::string num(double v) { return format_significant(v == 0.0 ? 0.0 : v, 17); }  // exact; no "-0"
std::string vec3(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

void add_origin(TiXmlElement* parent, const Transform<double>& X) {
  auto* o = new TiXmlElement("origin");
  o->SetAttribute("xyz", vec3(X.r));
  o->SetAttribute("rpy", vec3(rpy_from_rotation(X.pose_rotation())));
  parent->LinkEndChild(o);
}

TiXmlElement* add_link(TiXmlElement* robot, const std::string& name, const SpatialInertia<double>& I) {
  auto* link = new TiXmlElement("link");
  link->SetAttribute("name", name);
  if (I.m > 0) {
    auto* inertial = new TiXmlElement("inertial");
    add_origin(inertial, Transform<double>::translation(I.com()));
    auto* mass = new TiXmlElement("mass");
    mass->SetAttribute("value", num(I.m));
    inertial->LinkEndChild(mass);
    const Eigen::Matrix3d Ic = I.inertia_about_com();
    auto* in = new TiXmlElement("inertia");
    in->SetAttribute("ixx", num(Ic(0, 0)));
    in->SetAttribute("ixy", num(Ic(0, 1)));
    in->SetAttribute("ixz", num(Ic(0, 2)));
    in->SetAttribute("iyy", num(Ic(1, 1)));
    in->SetAttribute("iyz", num(Ic(1, 2)));
    in->SetAttribute("izz", num(Ic(2, 2)));
    inertial->LinkEndChild(in);
    link->LinkEndChild(inertial);
  }
  robot->LinkEndChild(link);
  return link;
}

TiXmlElement* add_joint(TiXmlElement* robot, const std::string& name, const char* type, const std::string& parent,
                        const std::string& child, const Transform<double>& X) {
  auto* j = new TiXmlElement("joint");
  j->SetAttribute("name", name);
  j->SetAttribute("type", type);
  add_origin(j, X);
  auto* p = new TiXmlElement("parent");
  p->SetAttribute("link", parent);
  j->LinkEndChild(p);
  auto* c = new TiXmlElement("child");
  c->SetAttribute("link", child);
  j->LinkEndChild(c);
  robot->LinkEndChild(j);
  return j;
}

}  // namespace

std::string to_urdf(const Model& m) {
  m.validate();
  TiXmlDocument doc;
  doc.LinkEndChild(new TiXmlDeclaration("1.0", "utf-8", ""));
  doc.LinkEndChild(new TiXmlComment(" written by bodytwin; units m, kg, kg*m^2, rad, N*m, rad/s "));
  auto* robot = new TiXmlElement("robot");
  robot->SetAttribute("name", m.name);
  doc.LinkEndChild(robot);

  add_link(robot, m.root_link, SpatialInertia<double>());
  auto parent_link = [&](int b) { return b < 0 ? m.root_link : m.body_name[b]; };
  for (int i = 0; i < m.nv(); ++i) {
    add_link(robot, m.body_name[i], m.body_inertia[i]);
    const bool revolute = m.joint_type[i] == JointType::Revolute;
    const bool unlimited = std::isinf(m.q_min[i]) && std::isinf(m.q_max[i]);
    const char* type = revolute ? (unlimited ? "continuous" : "revolute") : "prismatic";
    auto* j = add_joint(robot, m.dof_name[i], type, parent_link(m.parent[i]), m.body_name[i], m.X_tree[i]);
    auto* axis = new TiXmlElement("axis");
    axis->SetAttribute("xyz", vec3(m.axis[i]));
    j->LinkEndChild(axis);
    auto* lim = new TiXmlElement("limit");
    if (!unlimited) {
      if (std::isinf(m.q_min[i]) || std::isinf(m.q_max[i]))
        throw ModelError("joint '" + m.dof_name[i] + "': URDF cannot express a one-sided limit");
      lim->SetAttribute("lower", num(m.q_min[i]));
      lim->SetAttribute("upper", num(m.q_max[i]));
    }
    // URDF requires effort and velocity; 0 is its "not given" value.
    lim->SetAttribute("effort", num(std::isinf(m.tau_max[i]) ? 0.0 : m.tau_max[i]));
    lim->SetAttribute("velocity", num(std::isinf(m.qd_max[i]) ? 0.0 : m.qd_max[i]));
    j->LinkEndChild(lim);
  }
  for (const auto& f : m.frames) {
    add_link(robot, f.name, f.inertia);
    // The transform relative to the URDF parent (a body, or another frame on the same body).
    Transform<double> X = f.X_body;
    for (const auto& g : m.frames)
      if (g.name == f.urdf_parent) X = f.X_body * g.X_body.inverse();
    add_joint(robot, f.name + "_joint", "fixed", f.urdf_parent, f.name, X);
  }
  for (const auto& mk : m.markers) {
    add_link(robot, "marker_" + mk.name, SpatialInertia<double>());
    add_joint(robot, "marker_" + mk.name + "_joint", "fixed", parent_link(mk.body), "marker_" + mk.name,
              Transform<double>::translation(mk.position));
  }

  auto* ext = new TiXmlElement("bodytwin");
  ext->SetAttribute("version", "1");
  for (const auto& g : m.groups) {
    auto* e = new TiXmlElement("group");
    e->SetAttribute("name", g.name);
    std::string dofs;
    for (int d : g.dofs) dofs += (dofs.empty() ? "" : " ") + m.dof_name[d];
    e->SetAttribute("dofs", dofs);
    e->SetAttribute("order", g.rotation_order);
    ext->LinkEndChild(e);
  }
  for (const auto& s : m.segments) {
    auto* e = new TiXmlElement("segment");
    e->SetAttribute("name", s.name);
    e->SetAttribute("link", m.body_name[s.body]);
    ext->LinkEndChild(e);
  }
  robot->LinkEndChild(ext);

  TiXmlPrinter printer;
  printer.SetIndent("  ");
  doc.Accept(&printer);
  return printer.CStr();
}

void save_urdf(const Model& model, const std::string& path, const std::vector<std::string>& inputs) {
  write_file_atomic(path, to_urdf(model), inputs);
}

}  // namespace bodytwin
