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

/// What the whole body's vertical balance needs at one motion sample.
struct SampleBalance {
  double up_force = 0;     ///< [N] vertical external force: plates applied plus carried loads
  double com_up = 0;       ///< [m] height of the whole-body centre of mass
  bool accounted = false;  ///< every foot on a plate applied to it, or off the floor, and one on a plate
};

/// Height [m] of the plates' surface along `up`: the mean of the centre of
/// pressure's height over the loaded samples (NaN if no plate is loaded).
double floor_height(const Recording& forces, const std::vector<Eigen::MatrixXd>& wrenches, const Eigen::Vector3d& up,
                    const IdOptions& o) {
  double sum = 0;
  long n = 0;
  for (size_t p = 0; p < wrenches.size(); ++p)
    for (Eigen::Index a = 0; a < wrenches[p].rows(); ++a) {
      const Eigen::Vector3d cop = forces.force_plates[p].cop.col(a);
      if (forces.force_plates[p].normal.dot(wrenches[p].row(a).tail<3>()) > o.contact_force && cop.allFinite())
        sum += up.dot(cop), ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : NAN;
}

/// Whether every body with contact points is on a plate (`on_plate`) or has
/// all of them more than 2 cm above the floor, with at least one on a plate:
/// then the plates measure every contact with the ground.
bool feet_accounted(const Data& data, const std::vector<ContactPoint>& points, const std::vector<bool>& on_plate,
                    double floor, const Eigen::Vector3d& up) {
  if (!std::isfinite(floor) || std::find(on_plate.begin(), on_plate.end(), true) == on_plate.end()) return false;
  for (const ContactPoint& c : points)
    if (!on_plate[static_cast<size_t>(c.body)] && up.dot(point_position(data, c.body, c.local)) - floor <= 0.02)
      return false;
  return true;
}

/// The mass the plates imply (Newton's second law for the whole body along
/// the vertical, F = m (g + a_com), least squares over the accounted samples
/// with a central-difference COM acceleration); NaN without such samples.
double plate_mass(const std::vector<SampleBalance>& b, double h, double g, int& samples) {
  double fa = 0, aa = 0;
  samples = 0;
  for (size_t k = 1; k + 1 < b.size(); ++k) {
    if (!b[k].accounted) continue;
    const double a = (b[k + 1].com_up - 2 * b[k].com_up + b[k - 1].com_up) / (h * h);
    fa += b[k].up_force * (g + a), aa += (g + a) * (g + a);
    ++samples;
  }
  return samples > 0 && aa > 0 ? fa / aa : NAN;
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
  s.model_mass = model.total_mass();
  s.body_weight = s.model_mass * model.gravity.norm();
  const Eigen::Vector3d up = -model.gravity.normalized();
  const double floor = floor_height(forces, wrenches, up, o);
  std::vector<bool> all(static_cast<size_t>(s.q.rows()), true), supported(all.size(), false);
  std::vector<SampleBalance> balance(all.size());
  for (Eigen::Index r = 0; r < s.q.rows(); ++r) {
    const Eigen::VectorXd q = s.q.row(r).transpose(), qd = s.qd.row(r).transpose(), qdd = s.qdd.row(r).transpose();
    forward_kinematics(model, data, q);
    std::fill(f_ext.begin(), f_ext.end(), Vec6<double>::Zero());
    std::vector<bool> on_plate(static_cast<size_t>(model.nv()), false);
    SampleBalance& b = balance[static_cast<size_t>(r)];
    for (size_t p = 0; p < wrenches.size(); ++p) {
      const long a = std::lround((time[r] - t0) * forces.analog_rate);
      if (a < 0 || a >= wrenches[p].rows()) continue;
      const Eigen::Matrix<double, 6, 1> w = wrenches[p].row(a).transpose();
      const ForcePlate& fp = forces.force_plates[p];
      if (!(fp.normal.dot(w.tail<3>()) > o.contact_force)) continue;  // the plate's vertical force
      const Eigen::Vector3d cop = fp.cop.col(a);
      const int body = std::isnan(cop.x()) ? -1 : nearest_body(data, points, cop, fp.normal, o.max_cop_distance);
      if (body < 0) {
        ++s.contacts[p].unassigned;
        continue;
      }
      f_ext[static_cast<size_t>(body)] += w;
      on_plate[static_cast<size_t>(body)] = true;
      b.up_force += up.dot(w.tail<3>());
      s.contacts[p].body = model.body_name[body];
      ++s.contacts[p].samples;
    }
    for (size_t l = 0; l < load.size(); ++l) {
      if (!load[l].carried[static_cast<size_t>(r)]) continue;
      const Eigen::Vector3d F = load[l].force.col(r) / static_cast<double>(load_bodies[l].size());
      const Eigen::Vector3d p = load[l].point.col(r);
      for (const int k : load_bodies[l]) {
        f_ext[static_cast<size_t>(k)].head<3>() += p.cross(F);
        f_ext[static_cast<size_t>(k)].tail<3>() += F;
      }
      b.up_force += up.dot(F) * static_cast<double>(load_bodies[l].size());
    }
    s.tau.row(r) = rnea(model, data, q, qd, qdd, f_ext).transpose();
    b.com_up = up.dot(center_of_mass(model, data));
    b.accounted = feet_accounted(data, points, on_plate, floor, up);
    supported[static_cast<size_t>(r)] = b.accounted;
    s.supported_samples += b.accounted;
  }
  s.plate_mass = plate_mass(balance, h, model.gravity.norm(), s.plate_mass_samples);
  const std::vector<std::string> slides = {"root_tx", "root_ty", "root_tz"};
  const std::vector<std::string> turns = {"root_tilt", "root_list", "root_rotation"};
  s.residual_force_rms = residual_rms(model, s.tau, slides, all);
  s.residual_moment_rms = residual_rms(model, s.tau, turns, all);
  s.supported_force_rms = residual_rms(model, s.tau, slides, supported);
  s.supported_moment_rms = residual_rms(model, s.tau, turns, supported);
  if (const double m = model.total_mass(); std::abs(s.plate_mass - m) > 0.05 * m)
    s.warnings.push_back("the plates carry the body as if it weighed " + format_significant(s.plate_mass, 3) +
                         " kg (over " + std::to_string(s.plate_mass_samples) +
                         " samples with every foot on a plate or in the air), the model weighs " +
                         format_significant(m, 3) + " kg: check the subject's mass (the subject file's mass_kg)");
  for (const auto& c : s.contacts)
    if (c.unassigned > 0)
      s.warnings.push_back("force plate " + std::to_string(c.plate) + ": " + std::to_string(c.unassigned) +
                           " loaded samples with no foot within " + format_significant(o.max_cop_distance, 3) +
                           " m of the centre of pressure; left out");
  return s;
}

}  // namespace bodytwin::calib
