#include "calib/mri/mri_inertia.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::mri {
namespace {

// Landmark pairs (scanner, segment frame) per segment, resolved before any
// heavy work so that a bad landmark fails fast.
using Pairs = std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>>;
std::map<std::string, Pairs> resolve_landmarks(const LabelMap& map, const Model* model) {
  std::map<std::string, Pairs> out;
  for (const auto& [segment, list] : map.landmarks) {
    Pairs& pairs = out[segment];
    for (std::size_t p = 0; p < list.size(); ++p) {
      const Landmark& l = list[p];
      const std::string where = map.source + ": landmarks/" + segment + "/" + std::to_string(p);
      Eigen::Vector3d m = l.model;
      if (!l.has_model_point) {
        if (!model) throw InputError(where + ": marker '" + l.marker + "' needs a model (--model) to look it up");
        const int mk = model->marker_index(l.marker);
        if (mk < 0) throw InputError(where + ": the model has no marker '" + l.marker + "'");
        const int seg = model->segment_index(segment);
        if (seg < 0)
          throw InputError(where + ": the model has no segment '" + segment + "' for marker '" + l.marker + "'");
        if (model->markers[mk].body != model->segments[seg].body)
          throw InputError(where + ": marker '" + l.marker + "' is not on segment '" + segment + "' in the model");
        m = model->markers[mk].position;
      }
      pairs.first.push_back(l.scanner);
      pairs.second.push_back(m);
    }
    if (pairs.first.size() < 3)
      throw InputError(map.source + ": landmarks/" + segment + ": " + std::to_string(pairs.first.size()) +
                       " points; registration needs at least 3");
  }
  return out;
}

void mass_profile(const LabelVolume& vol, const std::vector<std::uint32_t>& voxels, const LabelDensities& density,
                  SegmentResult& r) {
  if (voxels.empty() || !(r.scanner.mass > 0)) return;
  const Eigen::Vector3d a = r.scanner.principal_axes.col(0);
  const std::size_t nx = vol.dim[0], nxy = nx * vol.dim[1];
  std::vector<double> s(voxels.size());
  double lo = 1e300, hi = -1e300;
  for (std::size_t n = 0; n < voxels.size(); ++n) {
    const std::uint32_t v = voxels[n];
    s[n] = (vol.centre(v % nx, (v / nx) % vol.dim[1], v / nxy) - r.scanner.com).dot(a);
    lo = std::min(lo, s[n]), hi = std::max(hi, s[n]);
  }
  const double width = std::max((hi - lo) / 60.0, vol.spacing().maxCoeff());
  const int bins = static_cast<int>(std::floor((hi - lo) / width)) + 1;
  std::vector<double> mass(bins, 0.0);
  const double dv = vol.voxel_volume();
  for (std::size_t n = 0; n < voxels.size(); ++n)
    mass[std::min(bins - 1, static_cast<int>((s[n] - lo) / width))] += density(vol.labels[voxels[n]]) * dv;
  for (int b = 0; b < bins; ++b) {
    r.profile_position.push_back(lo + (b + 0.5) * width);
    r.profile_density.push_back(mass[b] / width);
  }
}

nlohmann::json mat(const Eigen::Matrix3d& M) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back({M(r, 0), M(r, 1), M(r, 2)});
  return j;
}
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Throws if the voxel spacing is outside the options' range (a unit error).
void check_spacing(const LabelVolume& volume, const MriInertiaOptions& o) {
  const Eigen::Vector3d sp = volume.spacing();
  if (sp.minCoeff() >= o.min_voxel_spacing && sp.maxCoeff() <= o.max_voxel_spacing) return;
  const auto mm = [](double m) { return format_significant(m * 1e3, 4); };
  throw InputError(volume.source + ": voxel spacing " + mm(sp.x()) + " x " + mm(sp.y()) + " x " + mm(sp.z()) +
                   " mm is outside " + mm(o.min_voxel_spacing) + "-" + mm(o.max_voxel_spacing) +
                   " mm, which no body scan has; check the header's pixdim and units (or --spacing-mm)");
}

/// RMS distance of the points from their centroid [m].
double spread(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : p) c += x;
  c /= static_cast<double>(p.size());
  double ss = 0;
  for (const auto& x : p) ss += (x - c).squaredNorm();
  return std::sqrt(ss / static_cast<double>(p.size()));
}

/// Throws if a registration's residual is beyond the limit, with the likely cause.
void check_registration(const RigidFit& fit, const Pairs& pairs, const std::string& where, double max_rms) {
  if (fit.rms_residual <= max_rms) return;
  const double ratio = spread(pairs.first) / spread(pairs.second);
  std::string cause = "check that each scanner_m point pairs with the same model_m point";
  if (ratio > 5 || ratio < 0.2)
    cause = "the scanner points spread " + format_significant(ratio, 4) +
            " times as far as the model points: give both in metres (mm given as m?)";
  throw InputError(where + ": rigid registration RMS residual " + format_significant(fit.rms_residual * 1e3, 3) +
                   " mm exceeds " + format_significant(max_rms * 1e3, 3) + " mm; " + cause);
}

}  // namespace

std::string MriInertiaOptions::validate() const {
  if (std::string w = cleanup.validate(); !w.empty()) return "cleanup: " + w;
  if (std::string w = cloud.validate(); !w.empty()) return "cloud: " + w;
  if (!(min_voxel_spacing > 0 && max_voxel_spacing > min_voxel_spacing))
    return "voxel spacing limits must satisfy 0 < min_voxel_spacing < max_voxel_spacing";
  if (!(max_registration_rms > 0)) return "max_registration_rms must be > 0";
  if (!(max_segment_mass > 0)) return "max_segment_mass must be > 0";
  return "";
}

MriInertiaSummary compute_mri_inertia(LabelVolume& volume, const LabelMap& map, const MriInertiaOptions& o,
                                      const Model* model) {
  const auto t0 = std::chrono::steady_clock::now();
  if (const std::string why = o.validate(); !why.empty()) throw InputError("mri-inertia options: " + why);
  MriInertiaSummary s;
  s.volume_source = volume.source;
  s.map_source = map.source;
  const auto say = [&](const std::string& msg) {
    if (!o.progress) return;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.progress("[" + format_fixed(t, 2) + " s] " + msg);
  };
  const std::map<std::string, Pairs> landmarks = resolve_landmarks(map, model);
  check_spacing(volume, o);
  // Registrations first: a landmark error costs no clean-up or outlier removal.
  std::map<std::string, RigidFit> fits;
  for (const auto& [segment, pairs] : landmarks) {
    const std::string where = map.source + ": landmarks/" + segment;
    try {
      fits[segment] = fit_rigid(pairs.first, pairs.second);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    check_registration(fits[segment], pairs, where, o.max_registration_rms);
  }
  if (o.clean) {
    std::vector<std::int32_t> labels;
    for (const auto& kv : map.labels) labels.push_back(kv.first);
    s.cleanup = clean_labels(volume, o.cleanup, labels);
    say("clean-up removed " + std::to_string(s.cleanup.voxels_removed()) + " island voxels, filled " +
        std::to_string(s.cleanup.voxels_filled()) + " hole voxels");
  }
  std::vector<SegmentCloud> clouds = segment_clouds(volume, map, &s.warnings);
  for (const auto& landmark : landmarks) {
    const std::string& segment = landmark.first;  // a named copy: C++17 lambdas cannot capture structured bindings
    if (std::none_of(clouds.begin(), clouds.end(), [&](const SegmentCloud& c) { return c.name == segment; }))
      s.warnings.push_back(map.source + ": landmarks for '" + segment +
                           "', which is not a segment of the scan; ignored");
  }
  say("grouped voxels into " + std::to_string(clouds.size()) + " segments");
  std::map<std::int32_t, double> rho_of_label;
  for (const auto& [label, e] : map.labels) rho_of_label[label] = map.density(e.tissue);
  const LabelDensities density(rho_of_label);
  const double dv = volume.voxel_volume();
  const LabelIndex slot_of(map);
  for (SegmentCloud& c : clouds) {
    SegmentResult r;
    r.name = c.name;
    r.labels = c.labels;
    r.outliers_removed = remove_outliers(volume, map, c, o.cloud);
    say(c.name + ": outlier removal done");
    r.scanner = voxel_inertia(volume, c.voxels, density);
    if (!(r.scanner.mass <= o.max_segment_mass))
      throw InputError(volume.source + ": segment " + c.name + " weighs " + format_significant(r.scanner.mass, 3) +
                       " kg (over " + format_significant(o.max_segment_mass, 3) +
                       " kg, more than any body segment); check the voxel spacing and the tissue densities in " +
                       map.source);
    std::vector<std::size_t> per_slot(slot_of.size(), 0);
    for (const std::uint32_t v : c.voxels) ++per_slot[slot_of(volume.labels[v])];
    std::map<std::string, std::size_t> per_tissue;
    int slot = 0;
    for (const auto& kv : map.labels) per_tissue[kv.second.tissue] += per_slot[slot++];
    for (auto it = per_tissue.begin(); it != per_tissue.end();) it = it->second ? std::next(it) : per_tissue.erase(it);
    for (const auto& [tissue, n] : per_tissue) r.tissues.push_back({tissue, n, n * dv * map.density(tissue)});
    mass_profile(volume, c.voxels, density, r);
    say(c.name + ": mass properties done");
    r.pcl = pcl_cross_check(volume, c.voxels, density, r.scanner, o.cloud);
    if (const auto fit = fits.find(c.name); fit != fits.end()) {
      r.registration = fit->second;
      r.segment = transformed(r.scanner, r.registration);
      r.registered = true;
    }
    std::ostringstream msg;
    msg << std::fixed << std::setprecision(4) << c.name << ": " << c.voxels.size() << " voxels, " << r.scanner.mass
        << " kg" << (r.outliers_removed ? ", " + std::to_string(r.outliers_removed) + " outliers removed" : "")
        << (r.registered ? ", registered" : "");
    say(msg.str());
    s.segments.push_back(std::move(r));
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

std::string to_json(const MriInertiaSummary& s) {
  nlohmann::json j;
  j["volume"] = s.volume_source;
  j["label_map"] = s.map_source;
  j["cleanup"] = nlohmann::json::array();
  for (const auto& l : s.cleanup.labels)
    j["cleanup"].push_back({{"label", l.label},
                            {"islands_removed", l.islands_removed},
                            {"voxels_removed", l.voxels_removed},
                            {"holes_filled", l.holes_filled},
                            {"voxels_filled", l.voxels_filled}});
  j["segments"] = nlohmann::json::array();
  for (const auto& r : s.segments) {
    nlohmann::json g;
    g["name"] = r.name;
    g["labels"] = r.labels;
    g["voxels"] = r.scanner.voxel_count;
    g["volume_m3"] = r.scanner.volume;
    g["mass_kg"] = r.scanner.mass;
    g["com_scanner_m"] = vec(r.scanner.com);
    g["inertia_com_scanner_kgm2"] = mat(r.scanner.inertia_com);
    g["principal_moments_kgm2"] = vec(r.scanner.principal_moments);
    g["principal_axes"] = nlohmann::json::array();
    for (int a = 0; a < 3; ++a) g["principal_axes"].push_back(vec(r.scanner.principal_axes.col(a)));
    g["tissues"] = nlohmann::json::array();
    for (const auto& t : r.tissues)
      g["tissues"].push_back({{"tissue", t.tissue}, {"voxels", t.voxels}, {"mass_kg", t.mass}});
    g["outliers_removed"] = r.outliers_removed;
    g["mass_profile"] = {{"position_m", r.profile_position}, {"density_kg_per_m", r.profile_density}};
    if (r.pcl.done) {
      nlohmann::json dev = nlohmann::json::array();
      for (int a = 0; a < 3; ++a)
        dev.push_back(std::isnan(r.pcl.axis_deviation_deg[a]) ? nlohmann::json()
                                                              : nlohmann::json(r.pcl.axis_deviation_deg[a]));
      g["pcl_cross_check"] = {{"points", r.pcl.points},
                              {"centroid_m", vec(r.pcl.centroid)},
                              {"centroid_distance_m", r.pcl.centroid_distance},
                              {"axis_deviation_deg", dev}};
    }
    if (r.registered) {
      g["registration"] = {{"rms_m", r.registration.rms_residual},
                           {"max_m", r.registration.max_residual},
                           {"points", r.registration.points},
                           {"R", mat(r.registration.R)},
                           {"t_m", vec(r.registration.t)}};
      g["com_segment_m"] = vec(r.segment.com);
      g["inertia_com_segment_kgm2"] = mat(r.segment.inertia_com);
    }
    j["segments"].push_back(g);
  }
  j["warnings"] = s.warnings;
  return j.dump(2) + "\n";
}

std::string to_csv(const MriInertiaSummary& s) {
  std::ostringstream out;
  out << "segment,voxels,volume_m3,mass_kg,com_x_m,com_y_m,com_z_m,Ixx_kgm2,Iyy_kgm2,Izz_kgm2,Ixy_kgm2,Ixz_kgm2,Iyz_"
         "kgm2,"
         "I1_kgm2,I2_kgm2,I3_kgm2,registration_rms_m\n";
  out << std::setprecision(10);
  for (const auto& r : s.segments) {
    const auto& p = r.scanner;
    out << r.name << "," << p.voxel_count << "," << p.volume << "," << p.mass << "," << p.com.x() << "," << p.com.y()
        << "," << p.com.z() << "," << p.inertia_com(0, 0) << "," << p.inertia_com(1, 1) << "," << p.inertia_com(2, 2)
        << "," << p.inertia_com(0, 1) << "," << p.inertia_com(0, 2) << "," << p.inertia_com(1, 2) << ","
        << p.principal_moments[0] << "," << p.principal_moments[1] << "," << p.principal_moments[2] << ",";
    if (r.registered) out << r.registration.rms_residual;
    out << "\n";
  }
  return out.str();
}

}  // namespace bodytwin::mri
