# libFuzzer harnesses for every user-facing parser: the recordings (C3D, TRC,
# marker CSV, OpenSim .mot/.sto, plate tables), the subject file, URDF, NIfTI
# label volumes, label maps, the dynamometer CSV and the motion CSVs. A
# separate project so that it compiles ONLY the sources those parsers need
# (the libraries they live in pull Ceres, OpenCV and PCL): configure with
# clang, see scripts/fuzz.
cmake_minimum_required(VERSION 3.22)
project(bodytwin_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(RECORDING_SOURCES
  ${ROOT}/calib/recording.cpp ${ROOT}/calib/byte_source.cpp ${ROOT}/calib/c3d_params.cpp
  ${ROOT}/calib/c3d_reader.cpp ${ROOT}/calib/c3d_writer.cpp ${ROOT}/calib/force_plate.cpp
  ${ROOT}/core/text.cpp ${ROOT}/core/format.cpp ${ROOT}/calib/trc.cpp ${ROOT}/calib/csv_markers.cpp
  ${ROOT}/calib/gaps.cpp ${ROOT}/calib/filter.cpp ${ROOT}/core/atomic_file.cpp ${ROOT}/calib/opensim_table.cpp
  ${ROOT}/calib/plate_table.cpp)
# Line tables only: what sanitizer stack traces need, and 15 % less compile time than -g.
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -gline-tables-only)

add_library(recording_fuzz STATIC ${RECORDING_SOURCES})
target_include_directories(recording_fuzz PUBLIC ${ROOT})
target_link_libraries(recording_fuzz PUBLIC Eigen3::Eigen)
target_compile_options(recording_fuzz PUBLIC ${SAN} -fsanitize=fuzzer-no-link)

foreach(h c3d trc csv opensim plates)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_link_libraries(fuzz_${h} PRIVATE recording_fuzz)
  target_link_options(fuzz_${h} PRIVATE ${SAN} -fsanitize=fuzzer)
endforeach()

# The other parsers: only their sources (and what those call), compiled once
# for the harnesses and parser_tests; each harness links the objects it uses.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)
add_library(parsers_fuzz STATIC
  ${ROOT}/calib/subject.cpp ${ROOT}/calib/yaml_keys.cpp ${ROOT}/calib/marker_set.cpp ${ROOT}/calib/joint_method.cpp
  ${ROOT}/model/fullbody_template.cpp ${ROOT}/model/deleva1996.cpp ${ROOT}/model/urdf_import.cpp
  ${ROOT}/model/urdf_export.cpp ${ROOT}/calib/mri/nifti.cpp ${ROOT}/calib/mri/label_volume.cpp
  ${ROOT}/calib/mri/label_map.cpp ${ROOT}/identify/csv_table.cpp ${ROOT}/identify/dynamometer_session.cpp
  ${ROOT}/identify/inverse_dynamics_csv.cpp ${ROOT}/calib/motion_table.cpp)
target_link_libraries(parsers_fuzz PUBLIC recording_fuzz yaml-cpp PkgConfig::URDFDOM PkgConfig::TINYXML ZLIB::ZLIB)
foreach(h subject urdf nifti label_map dynamometer motion)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_link_libraries(fuzz_${h} PRIVATE parsers_fuzz)
  target_link_options(fuzz_${h} PRIVATE ${SAN} -fsanitize=fuzzer)
endforeach()
# Relative paths in a subject file resolve against this folder (its marker set is ../marker_sets/...).
target_compile_definitions(fuzz_subject PRIVATE FUZZ_SUBJECT_DIR="${ROOT}/data/sample_subject")

# The recording unit tests under the same sanitizers, again without the rest of
# calib/ (not built by default: cmake --build build/fuzz --target recording_tests).
find_package(GTest REQUIRED)
add_executable(recording_tests EXCLUDE_FROM_ALL
  ${ROOT}/tests/calib/test_c3d_read.cpp ${ROOT}/tests/calib/test_c3d_write.cpp ${ROOT}/tests/calib/test_trc.cpp
  ${ROOT}/tests/calib/test_force_plates.cpp ${ROOT}/tests/calib/test_processing.cpp)
target_link_libraries(recording_tests PRIVATE recording_fuzz GTest::gtest GTest::gtest_main)
target_link_options(recording_tests PRIVATE ${SAN})
target_compile_options(recording_tests PRIVATE ${SAN})
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
target_compile_definitions(recording_tests PRIVATE BODYTWIN_DATA_DIR="${ROOT}/data" BODYTWIN_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")

# The unit tests of those parsers, likewise (cmake --build build/fuzz --target parser_tests).
add_executable(parser_tests EXCLUDE_FROM_ALL
  ${ROOT}/tests/calib/test_subject.cpp ${ROOT}/tests/model/test_urdf.cpp ${ROOT}/tests/calib/test_mri_nifti.cpp
  ${ROOT}/tests/calib/test_mri_labelmap.cpp ${ROOT}/tests/identify/test_dynamometer_input.cpp
  ${ROOT}/tests/identify/test_inverse_dynamics_csv.cpp ${ROOT}/calib/mri/voxel_inertia.cpp)
target_link_libraries(parser_tests PRIVATE parsers_fuzz GTest::gtest GTest::gtest_main)
target_link_options(parser_tests PRIVATE ${SAN})
target_compile_options(parser_tests PRIVATE ${SAN})
target_compile_definitions(parser_tests PRIVATE BODYTWIN_DATA_DIR="${ROOT}/data" BODYTWIN_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
