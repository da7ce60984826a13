#pragma once
/// \file
/// A model's description as JSON, the one `bodytwin model info --json` prints
/// and the Python `Model.info()` returns, so both give the same keys.

#include <nlohmann/json.hpp>

#include "model/model.hpp"

namespace bodytwin {

/// Keys: name, nv, dof_names, bodies, total_mass_kg [kg], markers (names),
/// segments (name, link, mass_kg [kg]), groups (name, dofs, order).
nlohmann::json model_info_json(const Model& m);

}  // namespace bodytwin
