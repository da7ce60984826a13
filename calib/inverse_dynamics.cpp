#include "calib/inverse_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "calib/filter.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "model/kinematics.hpp"
#include "model/rnea.hpp"

namespace bodytwin::calib {

namespace {

/// Central differences of uniformly sampled rows (one-sided at the ends).
Eigen::MatrixXd derivative(const Eigen::MatrixXd& x, double h) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd d(n, x.cols());
  d.row(0) = (x.row(1) - x.row(0)) / h;
  d.row(n - 1) = (x.row(n - 1) - x.row(n - 2)) / h;
  for (Eigen::Index i = 1; i + 1 < n; ++i) d.row(i) = (x.row(i + 1) - x.row(i - 1)) / (2 * h);
  return d;
}

void filter_columns(Eigen::MatrixXd& x, double rate, const IdOptions& o) {
  if (!(o.filter_hz > 0)) return;
  ButterworthOptions b;
  b.cutoff_hz = o.filter_hz;
  b.order = o.filter_order;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    Eigen::VectorXd col = x.col(c);
    butterworth_zero_lag(col, rate, b);
    x.col(c) = col;
  }
}

/// A plate's wrench on the subject about the world origin, [M; F] per analog
/// sample (zero where the plate reads no centre of pressure), filtered.
Eigen::MatrixXd plate_wrench(const ForcePlate& fp, double analog_rate, const IdOptions& o) {
  const Eigen::Index n = fp.force.cols();
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, 6);
  for (Eigen::Index s = 0; s < n; ++s) {
    if (std::isnan(fp.cop(0, s))) continue;
    const Eigen::Vector3d F = fp.force.col(s), c = fp.cop.col(s);
    w.row(s).head<3>() = (c.cross(F) + fp.moment.col(s)).transpose();
    w.row(s).tail<3>() = F.transpose();
  }
  filter_columns(w, analog_rate, o);
  return w;
}

/// The model's contact points: every *HEEL_CONTACT / *TOE_CONTACT marker, by body.
struct ContactPoint {
  int body;
  Eigen::Vector3d local;
};
std::vector<ContactPoint> contact_points(const Model& m) {
  std::vector<ContactPoint> out;
  for (const auto& mk : m.markers) {
    const auto ends = [&](const std::string& e) {
      return mk.name.size() >= e.size() && mk.name.compare(mk.name.size() - e.size(), e.size(), e) == 0;
    };
    if (ends("HEEL_CONTACT") || ends("TOE_CONTACT")) out.push_back({mk.body, mk.position});
  }
  return out;
}

/// The body whose contact point is nearest to `cop` on the plate's plane (normal
/// `up`), -1 if none within `max_distance`.
int nearest_body(const Data& data, const std::vector<ContactPoint>& points, const Eigen::Vector3d& cop,
                 const Eigen::Vector3d& up, double max_distance) {
  int best = -1;
  double best_d = max_distance;
  for (const auto& p : points) {
    const Eigen::Vector3d v = point_position(data, p.body, p.local) - cop;
    const double d = (v - up * up.dot(v)).norm();  // on the floor plane
    if (d < best_d) {
      best_d = d;
      best = p.body;
    }
  }
  return best;
}

void check_inputs(const Model& model, const std::vector<double>& time, const Eigen::MatrixXd& q) {
  if (q.cols() != model.nv() || static_cast<Eigen::Index>(time.size()) != q.rows())
    throw InputError("inverse dynamics: the motion has " + std::to_string(q.cols()) + " DoFs and " +
                     std::to_string(time.size()) + " times for " + std::to_string(q.rows()) + " rows; the model has " +
                     std::to_string(model.nv()) + " DoFs");
  if (q.rows() < 5) throw InputError("inverse dynamics: " + std::to_string(q.rows()) + " samples; give at least 5");
  if (!q.allFinite()) throw InputError("inverse dynamics: the motion has NaN; give frames IK solved (no gaps)");
  const double h = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  for (size_t i = 1; i < time.size(); ++i)
    if (!(std::abs(time[i] - time[i - 1] - h) <= 1e-6 * h + 1e-9))
      throw InputError("inverse dynamics: time is not uniformly spaced at row " + std::to_string(i) +
                       " (resample the motion)");
}

/// RMS over the selected samples of |τ| of the named root DoFs (residual force or moment).
double residual_rms(const Model& m, const Eigen::MatrixXd& tau, const std::vector<std::string>& dofs,
                    const std::vector<bool>& use) {
  double ss = 0;
  int n = 0;
  for (Eigen::Index r = 0; r < tau.rows(); ++r) {
    if (!use[static_cast<size_t>(r)]) continue;
    ++n;
    for (const auto& d : dofs)
      if (const int j = m.dof_index(d); j >= 0) ss += tau(r, j) * tau(r, j);
  }
  return n == 0 ? 0.0 : std::sqrt(ss / n);
}

/// Each load's samples at the motion's times, checked against the model's bodies.
std::vector<LoadSamples> load_samples(const Model& model, const std::vector<double>& time,
                                      const std::vector<CarriedLoad>& loads, const IdOptions& o, IdSummary& s,
                                      std::vector<std::vector<int>>& bodies) {
  std::vector<LoadSamples> out;
  for (const CarriedLoad& l : loads) {
    std::vector<int> b;
    for (const auto& name : l.bodies) {
      const int i = model.body_index(name);
      if (i < 0)
        throw InputError(l.source + ".bodies: the model has no body '" + name +
                         "' (give bodies of the model, e.g. hand_l, hand_r)");
      b.push_back(i);
    }
    bodies.push_back(b);
    out.push_back(sample_load(l, time, model.gravity, o.filter_hz, o.filter_order));
    LoadReport r{l.name, l.bodies};
    for (size_t k = 0; k < time.size(); ++k) {
      if (!out.back().carried[k]) continue;
      if (r.samples++ == 0) r.from = time[k];
      r.to = time[k];
      r.peak_force = std::max(r.peak_force, out.back().force.col(static_cast<Eigen::Index>(k)).norm());
    }
    if (r.samples == 0)
      s.warnings.push_back(l.source + " (" + l.name + "): never carried during the motion; no load applied");
    s.loads.push_back(r);
  }
  return out;
}

}  // namespace

std::string IdOptions::validate() const {
  if (!(filter_hz >= 0 && std::isfinite(filter_hz))) return "filter cut-off must be >= 0 Hz";
  if (filter_order < 2 || filter_order % 2 != 0) return "filter order must be even and >= 2";
  if (!(contact_force > 0)) return "contact force threshold must be > 0 N";
  if (!(max_cop_distance > 0)) return "the largest COP distance must be > 0 m";
  return "";
}

IdSummary inverse_dynamics(const Model& model, const std::vector<double>& time, const Eigen::MatrixXd& q_in,
                           const Recording& forces, const IdOptions& o, const std::vector<CarriedLoad>& loads) {
  if (const std::string bad = o.validate(); !bad.empty()) throw InputError("inverse dynamics: " + bad);
  check_inputs(model, time, q_in);
  IdSummary s;
  s.dofs = model.dof_name;
  s.time = time;
  const double h = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  s.q = q_in;
  filter_columns(s.q, 1 / h, o);
  s.qd = derivative(s.q, h);
  s.qdd = derivative(s.qd, h);
  const std::vector<ContactPoint> points = contact_points(model);
  std::vector<Eigen::MatrixXd> wrenches;
  for (size_t p = 0; p < forces.force_plates.size(); ++p) {
    wrenches.push_back(plate_wrench(forces.force_plates[p], forces.analog_rate, o));
    s.contacts.push_back({static_cast<int>(p + 1), "", 0, 0});
  }
  if (!forces.force_plates.empty() && points.empty())
    s.warnings.push_back("the model has no *HEEL_CONTACT/*TOE_CONTACT markers: plates are applied to no body");
  std::vector<std::vector<int>> load_bodies;
  const std::vector<LoadSamples> load = load_samples(model, time, loads, o, s, load_bodies);
  const double t0 = forces.time.size() > 0 ? forces.time[0] : 0.0;
  s.tau.resize(s.q.rows(), model.nv());
  Data data(model);
  std::vector<Vec6<double>> f_ext(static_cast<size_t>(model.nv()), Vec6<double>::Zero());
  s.body_weight = model.total_mass() * model.gravity.norm();
  std::vector<bool> all(static_cast<size_t>(s.q.rows()), true), supported(all.size(), false);
  for (Eigen::Index r = 0; r < s.q.rows(); ++r) {
    const Eigen::VectorXd q = s.q.row(r).transpose(), qd = s.qd.row(r).transpose(), qdd = s.qdd.row(r).transpose();
    forward_kinematics(model, data, q);
    std::fill(f_ext.begin(), f_ext.end(), Vec6<double>::Zero());
    double carried = 0;  // [N] vertical force applied
    for (size_t p = 0; p < wrenches.size(); ++p) {
      const long a = std::lround((time[r] - t0) * forces.analog_rate);
      if (a < 0 || a >= wrenches[p].rows()) continue;
      const Eigen::Matrix<double, 6, 1> w = wrenches[p].row(a).transpose();
      const ForcePlate& fp = forces.force_plates[p];
      const double up = fp.normal.dot(w.tail<3>());  // the plate's vertical force
      if (!(up > o.contact_force)) continue;
      const Eigen::Vector3d cop = fp.cop.col(a);
      const int body = std::isnan(cop.x()) ? -1 : nearest_body(data, points, cop, fp.normal, o.max_cop_distance);
      if (body < 0) {
        ++s.contacts[p].unassigned;
        continue;
      }
      f_ext[static_cast<size_t>(body)] += w;
      carried += up;
      s.contacts[p].body = model.body_name[body];
      ++s.contacts[p].samples;
    }
    for (size_t l = 0; l < load.size(); ++l) {
      if (!load[l].carried[static_cast<size_t>(r)]) continue;
      const Eigen::Vector3d F = load[l].force.col(r) / static_cast<double>(load_bodies[l].size());
      const Eigen::Vector3d p = load[l].point.col(r);
      for (const int b : load_bodies[l]) {
        f_ext[static_cast<size_t>(b)].head<3>() += p.cross(F);
        f_ext[static_cast<size_t>(b)].tail<3>() += F;
      }
    }
    s.tau.row(r) = rnea(model, data, q, qd, qdd, f_ext).transpose();
    supported[static_cast<size_t>(r)] = carried >= 0.8 * s.body_weight;
    s.supported_samples += supported[static_cast<size_t>(r)];
  }
  const std::vector<std::string> slides = {"root_tx", "root_ty", "root_tz"};
  const std::vector<std::string> turns = {"root_tilt", "root_list", "root_rotation"};
  s.residual_force_rms = residual_rms(model, s.tau, slides, all);
  s.residual_moment_rms = residual_rms(model, s.tau, turns, all);
  s.supported_force_rms = residual_rms(model, s.tau, slides, supported);
  s.supported_moment_rms = residual_rms(model, s.tau, turns, supported);
  for (const auto& c : s.contacts)
    if (c.unassigned > 0)
      s.warnings.push_back("force plate " + std::to_string(c.plate) + ": " + std::to_string(c.unassigned) +
                           " loaded samples with no foot within " + format_significant(o.max_cop_distance, 3) +
                           " m of the centre of pressure; left out");
  return s;
}

}  // namespace bodytwin::calib
