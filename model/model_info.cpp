#include "model/model_info.hpp"

namespace bodytwin {

nlohmann::json model_info_json(const Model& m) {
  nlohmann::json j;
  j["name"] = m.name;
  j["nv"] = m.nv();
  j["dof_names"] = m.dof_name;
  j["bodies"] = m.body_name;
  j["total_mass_kg"] = m.total_mass();
  j["markers"] = nlohmann::json::array();
  for (const auto& mk : m.markers) j["markers"].push_back(mk.name);
  j["segments"] = nlohmann::json::array();
  for (const auto& s : m.segments)
    j["segments"].push_back({{"name", s.name}, {"link", m.body_name[s.body]}, {"mass_kg", m.I[s.body].m}});
  j["groups"] = nlohmann::json::array();
  for (const auto& g : m.groups) {
    std::vector<std::string> d;
    for (int i : g.dofs) d.push_back(m.dof_name[i]);
    j["groups"].push_back({{"name", g.name}, {"dofs", d}, {"order", g.rotation_order}});
  }
  return j;
}

}  // namespace bodytwin
