# calib/: recordings (C3D/TRC/CSV), marker processing, joint centres, subject
# files, MRI inertia. OpenCV and PCL are linked PRIVATE: nothing outside the MRI
# translation units of this folder includes them (calib/mri/*.cpp; PCL only in
# calib/mri/segment_clouds.cpp, because its headers compile slowly).
find_package(ZLIB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL REQUIRED COMPONENTS common filters features)
bodytwin_library(bodytwin_calib DEPS bodytwin_model yaml-cpp ZLIB::ZLIB Ceres::ceres)
target_include_directories(bodytwin_calib SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_link_libraries(bodytwin_calib PRIVATE ${OpenCV_LIBS} ${PCL_LIBRARIES} nlohmann_json::nlohmann_json)
