# calib/mri/: segment inertia from segmented MRI/CT label volumes. OpenCV and
# PCL are linked PRIVATE and only this library links them; the `bodytwin`
# program does not link it (the `bodytwin-mri` helper in apps/mri/ does), so
# the other commands never load VTK, PCL or OpenCV. PCL is included only by
# segment_clouds.cpp, because its headers compile slowly.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL REQUIRED COMPONENTS common filters features)
bodytwin_library(bodytwin_mri DEPS bodytwin_model yaml-cpp ZLIB::ZLIB)
target_include_directories(bodytwin_mri SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_link_libraries(bodytwin_mri PRIVATE ${OpenCV_LIBS} ${PCL_LIBRARIES} nlohmann_json::nlohmann_json)
# Debian's PCL 1.13 is compiled as C++14, where Eigen gives PCL's point clouds a
# class operator new/delete (aligned_malloc); compiled as C++17 our copy of the
# same inline templates would use the global operator delete instead, and a
# cloud created inside libpcl_features but destroyed in our code mixes the two
# (ASan: alloc-dealloc-mismatch). Eigen's pre-C++17 over-alignment handling in
# this one file keeps both sides of the PCL boundary identical.
set_source_files_properties(segment_clouds.cpp PROPERTIES COMPILE_DEFINITIONS EIGEN_HAS_CXX17_OVERALIGN=0)
