# identify/: Ceres parameter identification of torque muscles.
bodytwin_library(bodytwin_identify DEPS bodytwin_model bodytwin_calib Ceres::ceres)
