#include "calib/mri/model_merge.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::mri {

double SegmentMerge::inertia_change() const {
  const double n = inertia_before.norm();
  return n > 0 ? (inertia_after - inertia_before).norm() / n : 0.0;
}

int MergeReport::replaced() const {
  return static_cast<int>(
      std::count_if(segments.begin(), segments.end(), [](const SegmentMerge& s) { return s.source == "mri"; }));
}

TotalMass parse_total_mass(const std::string& name, const std::string& where) {
  if (name == "keep") return TotalMass::Keep;
  if (name == "scan") return TotalMass::Scan;
  throw InputError(where + ": '" + name +
                   "': choose keep (rescale the segments the scan does not cover to keep the measured mass) or scan");
}

const char* to_string(TotalMass t) { return t == TotalMass::Keep ? "keep" : "scan"; }

namespace {

SpatialInertia<double> scaled(const SpatialInertia<double>& I, double f) {
  SpatialInertia<double> s = I;
  s.m *= f, s.h *= f, s.I *= f;
  return s;
}

/// Keep: scales the model-sourced segments (their bodies and massive fixed
/// frames) so the total returns to `total`; returns the factor.
double rescale_uncovered(Model& model, MergeReport& rep, const MergeOptions& o) {
  double scanned = 0, kept = 0;
  model.update_inertias();
  for (const Segment& seg : model.segments) {
    const bool mri = std::any_of(rep.segments.begin(), rep.segments.end(),
                                 [&](const SegmentMerge& r) { return r.segment == seg.name && r.source == "mri"; });
    (mri ? scanned : kept) += model.I[seg.body].m;
  }
  const double other = model.total_mass() - scanned - kept;  // bodies of no segment (none in the template)
  const double f = kept > 0 ? (rep.total_before - scanned - other) / kept : 1.0;
  if (!(f >= 1.0 / o.max_rescale && f <= o.max_rescale))
    throw InputError("MRI merge: the scanned segments weigh " + format_significant(scanned, 4) + " kg, which leaves " +
                     format_significant(rep.total_before - scanned - other, 4) + " kg of the model's " +
                     format_significant(rep.total_before, 4) + " kg for the " + format_significant(kept, 4) +
                     " kg of segments the scan does not cover (factor " + format_significant(f, 4) +
                     "): check the label map's densities and the scan's units, or set mri.total_mass: scan");
  for (const Segment& seg : model.segments) {
    const auto row = std::find_if(rep.segments.begin(), rep.segments.end(),
                                  [&](const SegmentMerge& r) { return r.segment == seg.name; });
    if (row == rep.segments.end() || row->source == "mri") continue;
    model.body_inertia[seg.body] = scaled(model.body_inertia[seg.body], f);
    for (auto& fr : model.frames)
      if (fr.body == seg.body && fr.inertia.m > 0) fr.inertia = scaled(fr.inertia, f);
  }
  return f;
}

}  // namespace

MergeReport merge_mri_inertia(Model& model, const std::vector<SegmentResult>& mri, const MergeOptions& options) {
  MergeReport rep;
  rep.total_mass = options.total_mass;
  model.update_inertias();
  rep.total_before = model.total_mass();
  for (const auto& r : mri)
    if (model.segment_index(r.name) < 0) rep.unmatched.push_back(r.name);
  for (const Segment& seg : model.segments) {
    SegmentMerge row;
    row.segment = seg.name;
    row.source = "model";
    const SpatialInertia<double>& before = model.I[seg.body];
    row.mass_before = before.m;
    row.com_before = before.com();
    row.inertia_before = before.inertia_about_com();
    const auto it = std::find_if(mri.begin(), mri.end(), [&](const SegmentResult& r) { return r.name == seg.name; });
    if (it == mri.end()) {
      row.note = "not in the scan";
    } else if (!it->registered) {
      row.note = "in the scan but not registered (give >= 3 landmarks for it in the label map)";
    } else {
      const InertialProperties& p = it->segment;
      model.body_inertia[seg.body] = SpatialInertia<double>::from_com(p.mass, p.com, p.inertia_com);
      for (auto& f : model.frames)
        if (f.body == seg.body && f.inertia.m > 0) {
          row.note += (row.note.empty() ? "" : "; ") + std::string("fixed frame '") + f.name + "' made massless";
          f.inertia = SpatialInertia<double>();
        }
      row.source = "mri";
      if (row.mass_before > 0 && std::abs(p.mass - row.mass_before) > options.regression_warning * row.mass_before)
        rep.warnings.push_back(seg.name + ": the scan gives " + format_significant(p.mass, 4) + " kg, " +
                               format_significant(100 * (p.mass - row.mass_before) / row.mass_before, 4) +
                               " % off the model's " + format_significant(row.mass_before, 4) +
                               " kg: check the segmentation and the label map's densities");
    }
    rep.segments.push_back(row);
  }
  if (options.total_mass == TotalMass::Keep && rep.replaced() > 0) {
    rep.rescale_factor = rescale_uncovered(model, rep, options);
    for (auto& row : rep.segments)
      if (row.source == "model")
        row.note += (row.note.empty() ? "" : "; ") + std::string("rescaled to keep the total mass");
  }
  model.update_inertias();
  model.validate();
  rep.total_after = model.total_mass();
  for (auto& row : rep.segments) {
    const SpatialInertia<double>& after = model.I[model.segments[model.segment_index(row.segment)].body];
    row.mass_after = after.m;
    row.com_after = after.com();
    row.inertia_after = after.inertia_about_com();
  }
  return rep;
}

std::string merge_csv(const MergeReport& rep) {
  std::ostringstream out;
  out << "segment,source,mass_before_kg,mass_after_kg,mass_change_kg,com_shift_m,inertia_change_rel,note\n"
      << std::setprecision(8);
  for (const auto& r : rep.segments)
    out << r.segment << "," << r.source << "," << r.mass_before << "," << r.mass_after << "," << r.mass_change() << ","
        << r.com_shift() << "," << r.inertia_change() << ",\"" << r.note << "\"\n";
  return out.str();
}

}  // namespace bodytwin::mri
