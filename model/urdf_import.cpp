// URDF import through urdfdom; see urdf.hpp for the mapping.
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <queue>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "model/urdf.hpp"

namespace bodytwin {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Collects urdfdom's console messages so they end up in our error message
/// instead of on stderr. urdfdom reports a value it cannot read (a mass
/// "1e999", an attribute missing) as an error and goes on with 0 in its place,
/// so its errors are kept apart: any of them makes the import fail.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> messages, errors;
};

/// Deepest element nesting accepted. A URDF nests 5 levels (robot, link,
/// visual, geometry, box), a Gazebo plugin's settings a few more; TinyXML and
/// urdfdom parse and free elements recursively, so a document nested tens of
/// thousands deep would overflow the stack.
constexpr int kMaxXmlDepth = 1000;

/// Refuses XML nested deeper than kMaxXmlDepth before any parser sees it,
/// counting start and end tags outside comments, CDATA sections,
/// declarations and quoted attribute values.
void check_nesting(const std::string& xml, const std::string& source) {
  int depth = 0;
  std::size_t i = 0;
  const auto skip_past = [&](const char* end) {
    const std::size_t at = xml.find(end, i);
    i = at == std::string::npos ? xml.size() : at + std::strlen(end);
  };
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else {
      const std::size_t tag = i;
      char quote = 0;  // the quote of the attribute value being scanned, if any
      for (++i; i < xml.size() && (quote || xml[i] != '>'); ++i) {
        if (quote && xml[i] == quote)
          quote = 0;
        else if (!quote && (xml[i] == '"' || xml[i] == '\''))
          quote = xml[i];
      }
      const bool end_tag = xml[tag + 1] == '/', empty_element = xml[i - 1] == '/';
      if (end_tag) {
        depth = std::max(depth - 1, 0);
      } else if (!empty_element && ++depth > kMaxXmlDepth) {
        const auto line = std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(tag), '\n') + 1;
        throw ParseError(source + ": line " + std::to_string(line),
                         "XML elements nested more than " + std::to_string(kMaxXmlDepth) +
                             " deep (a URDF needs fewer than 10); the file is damaged or not a URDF");
      }
      ++i;
    }
  }
}

/// Heaviest link accepted, kg. A human segment weighs under 50 kg and an
/// industrial robot's link under a tonne; 10 t per link is only reached by a
/// unit mistake (grams for kilograms) or a damaged value, which would swamp
/// the dynamics of every other body.
constexpr double kMaxLinkMass = 1e4;
/// Largest inertia entry accepted, kg·m²: the heaviest link (kMaxLinkMass)
/// with a radius of gyration of 10 m.
constexpr double kMaxLinkInertia = 1e6;

/// Attribute `name` of `e` as a finite number; throws ModelError naming the
/// link and the attribute otherwise (urdfdom would read such a value as 0).
double finite_attribute(const TiXmlElement& e, const char* name, const std::string& where, const char* unit) {
  const char* text = e.Attribute(name);
  if (!text)
    throw ModelError(where + ": <" + std::string(e.Value()) + "> has no " + name + " attribute; give it in " + unit);
  double v = 0;
  if (textio::parse_cell(text, v) != textio::CellKind::Number || !std::isfinite(v))
    throw ModelError(where + ": " + std::string(e.Value()) + " " + name + "=\"" + std::string(text).substr(0, 40) +
                     "\" is not a finite number; give it in " + unit);
  return v;
}

/// Checks the mass and inertia of one <inertial> element as the file states
/// them: numbers, finite, not negative and not implausibly large.
void check_inertial(const TiXmlElement& inertial, const std::string& where) {
  const TiXmlElement* mass = inertial.FirstChildElement("mass");
  if (!mass) throw ModelError(where + ": <inertial> has no <mass value=...>; give the link's mass in kg");
  const double m = finite_attribute(*mass, "value", where, "kg");
  if (m < 0)
    throw ModelError(where + ": mass " + std::string(mass->Attribute("value")) + " is negative; give it in kg");
  if (m > kMaxLinkMass)
    throw ModelError(where + ": mass " + std::string(mass->Attribute("value")) + " kg is more than " +
                     std::to_string(static_cast<int>(kMaxLinkMass)) +
                     " kg, implausible for one link; check the unit (URDF masses are in kg)");
  const TiXmlElement* inertia = inertial.FirstChildElement("inertia");
  if (!inertia) throw ModelError(where + ": <inertial> has no <inertia>; give ixx ixy ixz iyy iyz izz in kg·m²");
  const char* const entries[6] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};  // moments first, then products
  double value[6], largest = 0;
  for (int k = 0; k < 6; ++k) {
    value[k] = finite_attribute(*inertia, entries[k], where, "kg·m²");
    if (std::abs(value[k]) > kMaxLinkInertia)
      throw ModelError(where + ": inertia " + entries[k] + "=" + inertia->Attribute(entries[k]) + " kg·m² is beyond " +
                       std::to_string(static_cast<int>(kMaxLinkInertia)) +
                       ", implausible for one link; check the unit (URDF inertias are in kg·m²)");
    largest = std::max(largest, std::abs(value[k]));
  }
  // A moment below zero by more than rounding (the tolerance of inertia_of's
  // physical check); products of inertia may have either sign.
  for (int k = 0; k < 3; ++k)
    if (value[k] < -1e-9 * std::max(1e-12, largest))
      throw ModelError(where + ": inertia " + entries[k] + "=" + inertia->Attribute(entries[k]) +
                       " is negative; a moment of inertia is >= 0 kg·m²");
}

/// The <inertial> values of every link, checked before urdfdom reads them.
void check_inertials(const TiXmlElement& robot, const std::string& source) {
  for (const TiXmlElement* link = robot.FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    const std::string where = source + ": link '" + (link->Attribute("name") ? link->Attribute("name") : "") + "'";
    for (const TiXmlElement* in = link->FirstChildElement("inertial"); in; in = in->NextSiblingElement("inertial"))
      check_inertial(*in, where);
  }
}

/// Refuses a link that is the child of two joints and joints that form a
/// loop, before urdfdom sees them: urdfdom links a parent to its children by
/// shared_ptr while it builds its tree, and when it then gives up (on another
/// error) a loop built so far is never freed.
void check_tree(const TiXmlElement& robot, const std::string& source) {
  const auto link_of = [](const TiXmlElement& joint, const char* role) -> const char* {
    const TiXmlElement* e = joint.FirstChildElement(role);
    return e ? e->Attribute("link") : nullptr;
  };
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child link -> (parent link, joint)
  for (const TiXmlElement* j = robot.FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char *parent = link_of(*j, "parent"), *child = link_of(*j, "child");
    if (!parent || !child) continue;  // urdfdom names what is missing
    const std::string name = j->Attribute("name") ? j->Attribute("name") : "";
    const auto [at, fresh] = parent_of.emplace(child, std::make_pair(std::string(parent), name));
    if (!fresh)
      throw ParseError(source, "link '" + std::string(child) + "' is the child of joints '" + at->second.second +
                                   "' and '" + name + "'; a URDF is a tree: give each link exactly one parent joint");
  }
  for (const auto& [start, up] : parent_of) {
    std::string link = up.first;
    for (std::size_t steps = 0; steps <= parent_of.size(); ++steps) {
      if (link == start)
        throw ParseError(source, "joint '" + up.second + "' closes a loop of joints through link '" + start +
                                     "'; a URDF is a tree: give each link exactly one parent joint");
      const auto it = parent_of.find(link);
      if (it == parent_of.end()) break;
      link = it->second.first;
    }
  }
}

std::mutex g_urdfdom_mutex;  // console_bridge's handler is process-global

Eigen::Matrix3d rotation_of(const urdf::Rotation& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
}
Eigen::Vector3d vec_of(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

/// Transform parent link -> child link (joint frame at q = 0).
Transform<double> transform_of(const urdf::Pose& pose) {
  return Transform<double>::from_pose(rotation_of(pose.rotation), vec_of(pose.position));
}

SpatialInertia<double> inertia_of(const urdf::Link& link, const std::string& source) {
  if (!link.inertial) return SpatialInertia<double>();
  const auto& in = *link.inertial;
  if (!(in.mass >= 0) || !std::isfinite(in.mass))
    throw ParseError(source, "link '" + link.name + "': mass " + std::to_string(in.mass) + " is not a physical mass");
  Eigen::Matrix3d Ii;
  Ii << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!Ii.allFinite()) throw ParseError(source, "link '" + link.name + "': inertia has a non-finite entry");
  const Eigen::Matrix3d R = rotation_of(in.origin.rotation);
  const Eigen::Matrix3d Ic = R * Ii * R.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Ic);
  const Eigen::Vector3d p = es.eigenvalues();
  const double tol = 1e-9 * std::max(1e-12, p.cwiseAbs().maxCoeff());
  if (p.minCoeff() < -tol || p(0) + p(1) < p(2) - tol)
    throw ParseError(source, "link '" + link.name +
                                 "': inertia tensor is not physical (negative principal moment or triangle inequality "
                                 "violated); fix its <inertia> values");
  return SpatialInertia<double>::from_com(in.mass, vec_of(in.origin.position), Ic);
}

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream ss(s);
  std::vector<std::string> out;
  for (std::string w; ss >> w;) out.push_back(w);
  return out;
}

struct Importer {
  const urdf::ModelInterface& urdf;
  const std::string& source;
  std::map<std::string, int> joint_order;  // XML position of every joint
  std::vector<std::string>* warnings;
  Model m;
  std::map<std::string, int> link_body;                 // link -> movable body (-1 world)
  std::map<std::string, Transform<double>> link_frame;  // link -> transform from that body's frame

  void warn(const std::string& w) {
    if (warnings) warnings->push_back(source + ": " + w);
  }

  int order_of(const std::string& joint) const {
    auto it = joint_order.find(joint);
    return it == joint_order.end() ? 1 << 30 : it->second;
  }

  void add_floating_root(const std::string& link_name, const SpatialInertia<double>& I, const Transform<double>& X) {
    const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(), ez = Eigen::Vector3d::UnitZ();
    JointGroup g{
        "root", {}, "translations x, y, z (world); then tilt(y), list(x'), rotation(z''); singular at list = +-90 deg"};
    int b = -1;
    const char* names[6] = {"root_tx", "root_ty", "root_tz", "root_tilt", "root_list", "root_rotation"};
    const Eigen::Vector3d axes[6] = {ex, ey, ez, ey, ex, ez};
    for (int k = 0; k < 6; ++k) {
      const bool last = k == 5;
      const JointType t = k < 3 ? JointType::Prismatic : JointType::Revolute;
      b = m.add_body(b, k == 0 ? X : Transform<double>::identity(), t, axes[k], last ? I : SpatialInertia<double>(),
                     last ? link_name : link_name + "__" + names[k], names[k], k < 3 ? -100.0 : -kInf,
                     k < 3 ? 100.0 : kInf);
      g.dofs.push_back(b);
    }
    m.groups.push_back(g);
    link_body[link_name] = b;
    link_frame[link_name] = Transform<double>::identity();
  }

  void run(const UrdfOptions& opt) {
    auto root = urdf.getRoot();
    if (!root) throw ParseError(source, "URDF has no root link");
    m.name = urdf.getName();
    const SpatialInertia<double> root_I = inertia_of(*root, source);
    bool floating = opt.base == UrdfOptions::Base::Floating || (opt.base == UrdfOptions::Base::Auto && root_I.m > 0);
    if (floating) {
      m.root_link = "world";
      add_floating_root(root->name, root_I, Transform<double>::identity());
    } else {
      m.root_link = root->name;
      link_body[root->name] = -1;
      link_frame[root->name] = Transform<double>::identity();
      if (root_I.m > 0) warn("root link '" + root->name + "' has mass but the base is fixed: its inertia is ignored");
    }

    // Kahn's algorithm over joints, smallest XML position first.
    using Item = std::pair<int, const urdf::Joint*>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> ready;
    auto push_children = [&](const urdf::Link& link) {
      for (const auto& j : link.child_joints) ready.push({order_of(j->name), j.get()});
    };
    push_children(*root);
    while (!ready.empty()) {
      const urdf::Joint& j = *ready.top().second;
      ready.pop();
      auto child = urdf.getLink(j.child_link_name);
      if (!child)
        throw ParseError(source, "joint '" + j.name + "' names a missing child link '" + j.child_link_name + "'");
      // A link reached a second time has two parent joints or closes a loop;
      // the walk would go round it forever.
      if (link_body.count(child->name))
        throw ParseError(source, "joint '" + j.name + "' makes link '" + child->name +
                                     "' a child again (joints form a loop, or the link has two parents); a URDF is a "
                                     "tree: give each link exactly one parent joint");
      const int pb = link_body.at(j.parent_link_name);
      const Transform<double> X = transform_of(j.parent_to_joint_origin_transform) * link_frame.at(j.parent_link_name);
      const SpatialInertia<double> I = inertia_of(*child, source);
      switch (j.type) {
        case urdf::Joint::FIXED: {
          const bool marker = child->name.rfind("marker_", 0) == 0 && I.m == 0 && child->child_joints.empty();
          if (marker) {
            m.add_marker(child->name.substr(7), pb, X.r);  // X.r: the link origin in the body frame
          } else {
            m.add_frame(child->name, pb, X, I, j.parent_link_name);
            link_body[child->name] = pb;
            link_frame[child->name] = X;
          }
          break;
        }
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          Eigen::Vector3d axis = vec_of(j.axis);
          if (!(axis.norm() > 1e-12)) throw ParseError(source, "joint '" + j.name + "' has a zero axis");
          axis.normalize();
          double lo = -kInf, hi = kInf, vel = kInf, eff = kInf;
          if (j.type != urdf::Joint::CONTINUOUS && j.limits) {
            lo = j.limits->lower;
            hi = j.limits->upper;
            if (lo == 0 && hi == 0) lo = -kInf, hi = kInf;  // URDF default "no limits given"
          }
          if (j.limits) {
            if (j.limits->velocity > 0) vel = j.limits->velocity;
            if (j.limits->effort > 0) eff = j.limits->effort;
          }
          if (j.mimic) warn("joint '" + j.name + "' mimics another joint; it is imported as an independent DoF");
          const int b = m.add_body(pb, X, j.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute,
                                   axis, I, child->name, j.name, lo, hi);
          m.qd_max[b] = vel;
          m.tau_max[b] = eff;
          link_body[child->name] = b;
          link_frame[child->name] = Transform<double>::identity();
          break;
        }
        case urdf::Joint::FLOATING:
          if (m.nv() > 0 || pb != -1)
            throw ParseError(source, "joint '" + j.name + "': a floating joint is only supported at the root");
          add_floating_root(child->name, I, X);
          break;
        default:
          throw ParseError(source, "joint '" + j.name +
                                       "' has an unsupported type (planar or unknown); use revolute, "
                                       "prismatic, continuous, fixed or floating");
      }
      push_children(*child);
    }
  }
};

void read_extension(const TiXmlElement* robot, Model& m, const std::string& source) {
  const TiXmlElement* ext = robot->FirstChildElement("bodytwin");
  if (!ext) {
    // Third-party URDF: every DoF is its own group; every body with mass a segment.
    for (int i = 0; i < m.nv(); ++i) {
      const bool in_group = [&] {
        for (const auto& g : m.groups)
          for (int d : g.dofs)
            if (d == i) return true;
        return false;
      }();
      if (!in_group) m.groups.push_back(JointGroup{m.dof_name[i], {i}, m.dof_name[i]});
      if (m.body_inertia[i].m > 0) m.segments.push_back(Segment{m.body_name[i], i});
    }
    return;
  }
  m.groups.clear();
  for (const TiXmlElement* g = ext->FirstChildElement("group"); g; g = g->NextSiblingElement("group")) {
    JointGroup jg;
    jg.name = g->Attribute("name") ? g->Attribute("name") : "";
    jg.rotation_order = g->Attribute("order") ? g->Attribute("order") : "";
    for (const auto& d : split_words(g->Attribute("dofs") ? g->Attribute("dofs") : "")) {
      const int i = m.dof_index(d);
      if (i < 0) throw ParseError(source, "<bodytwin><group name=\"" + jg.name + "\"> names unknown joint '" + d + "'");
      jg.dofs.push_back(i);
    }
    m.groups.push_back(jg);
  }
  for (const TiXmlElement* s = ext->FirstChildElement("segment"); s; s = s->NextSiblingElement("segment")) {
    const std::string name = s->Attribute("name") ? s->Attribute("name") : "";
    const std::string link = s->Attribute("link") ? s->Attribute("link") : "";
    const int b = m.body_index(link);
    if (b < 0) throw ParseError(source, "<bodytwin><segment name=\"" + name + "\"> names unknown link '" + link + "'");
    m.segments.push_back(Segment{name, b});
  }
}

}  // namespace

UrdfOptions::Base parse_urdf_base(const std::string& text, const std::string& option) {
  if (text == "auto") return UrdfOptions::Base::Auto;
  if (text == "fixed") return UrdfOptions::Base::Fixed;
  if (text == "floating") return UrdfOptions::Base::Floating;
  throw InputError(option + ": '" + text + "' is not one of auto, fixed, floating");
}

Model parse_urdf(const std::string& xml, const std::string& source, const UrdfOptions& options,
                 std::vector<std::string>* warnings) {
  check_nesting(xml, source);
  // TinyXML (here and inside urdfdom) steps over a UTF-8 lead byte's whole
  // sequence without looking for the end of the text: a truncated sequence in
  // the last bytes would make it read past the string. NULs after the text
  // end it for TinyXML just the same and keep those reads inside the buffer.
  const std::string padded = xml + std::string(4, '\0');
  TiXmlDocument doc;
  doc.Parse(padded.c_str());
  if (doc.Error())
    throw ParseError(source, "not well-formed XML at line " + std::to_string(doc.ErrorRow()) + ": " + doc.ErrorDesc());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw ParseError(source, "no <robot> element: this is not a URDF file");
  check_inertials(*robot, source);
  check_tree(*robot, source);

  urdf::ModelInterfaceSharedPtr urdf_model;
  std::vector<std::string> messages, errors;
  {
    std::lock_guard<std::mutex> lock(g_urdfdom_mutex);
    CaptureHandler capture;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    urdf_model = urdf::parseURDF(padded);
    console_bridge::useOutputHandler(previous);
    messages = capture.messages;
    errors = capture.errors;
  }
  // urdfdom links hold their children by shared_ptr, so a loop in the file
  // (rejected below, or by the errors urdfdom reported) would keep its links
  // alive: cut every link's child lists when leaving, whatever happens.
  struct CutChildLists {
    urdf::ModelInterface* model;
    ~CutChildLists() {
      if (!model) return;
      for (auto& [name, link] : model->links_) {
        link->child_links.clear();
        link->child_joints.clear();
      }
    }
  } cut{urdf_model.get()};
  if (!urdf_model || !errors.empty()) {
    std::string why = messages.empty() ? "urdfdom rejected it" : messages.back();
    if (urdf_model) {  // what urdfdom read as 0, and the element it was in
      why.clear();
      for (const auto& e : errors) why += (why.empty() ? "" : "; ") + e;
    }
    for (auto& c : why)
      if (c == '\n') c = ' ';
    throw ParseError(source, "invalid URDF: " + why);
  }
  Importer imp{*urdf_model, source, {}, warnings, Model(), {}, {}};
  int k = 0;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
    if (j->Attribute("name")) imp.joint_order[j->Attribute("name")] = k++;
  imp.run(options);
  Model m = std::move(imp.m);
  read_extension(robot, m, source);
  m.update_inertias();
  try {
    m.validate();
  } catch (const ModelError& e) {
    throw ParseError(source, e.what());
  }
  return m;
}

Model load_urdf(const std::string& path, const UrdfOptions& options, std::vector<std::string>* warnings) {
  return parse_urdf(read_file(path), path, options, warnings);
}

}  // namespace bodytwin
