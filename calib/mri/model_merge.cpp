#include "calib/mri/model_merge.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"

namespace bodytwin::mri {

double SegmentMerge::inertia_change() const {
  const double n = inertia_before.norm();
  return n > 0 ? (inertia_after - inertia_before).norm() / n : 0.0;
}

int MergeReport::replaced() const {
  return static_cast<int>(
      std::count_if(segments.begin(), segments.end(), [](const SegmentMerge& s) { return s.source == "mri"; }));
}

MergeReport merge_mri_inertia(Model& model, const std::vector<SegmentResult>& mri) {
  MergeReport rep;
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
    }
    rep.segments.push_back(row);
  }
  model.update_inertias();
  model.validate();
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
