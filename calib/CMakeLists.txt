# calib/: recordings (C3D/TRC/CSV), marker processing, joint centres, subject
# files, MRI inertia. OpenCV and PCL are linked PRIVATE: nothing outside the MRI
# translation units of this folder includes them.
find_package(ZLIB REQUIRED)
bodytwin_library(bodytwin_calib DEPS bodytwin_model yaml-cpp ZLIB::ZLIB)
