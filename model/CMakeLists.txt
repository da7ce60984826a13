# model/: rigid-body model, spatial algebra, kinematics, dynamics, De Leva
# scaling tables, torque muscles, URDF import/export. Depends on core/ only.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
bodytwin_library(bodytwin_model DEPS bodytwin_core
  Eigen3::Eigen nlohmann_json::nlohmann_json Ceres::ceres
  PkgConfig::URDFDOM PkgConfig::TINYXML)
