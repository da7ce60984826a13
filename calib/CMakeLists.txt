# calib/: recordings (C3D/TRC/CSV), marker processing, joint centres, subject
# files. The MRI code (calib/mri/) is a library of its own, the only one that
# links OpenCV and PCL, so that nothing else loads them.
find_package(ZLIB REQUIRED)
bodytwin_library(bodytwin_calib DEPS bodytwin_model yaml-cpp ZLIB::ZLIB Ceres::ceres EXCLUDE "/calib/mri/")
target_link_libraries(bodytwin_calib PRIVATE nlohmann_json::nlohmann_json)
add_subdirectory(mri)
