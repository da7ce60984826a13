# libFuzzer harnesses for the recording parsers (C3D, TRC, CSV, OpenSim .mot/.sto). A separate
# project so that it compiles ONLY the recording sources of calib/ (the rest
# of bodytwin_calib pulls OpenCV/PCL): configure with clang, see scripts/fuzz.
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
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

add_library(recording_fuzz STATIC ${RECORDING_SOURCES})
target_include_directories(recording_fuzz PUBLIC ${ROOT})
target_link_libraries(recording_fuzz PUBLIC Eigen3::Eigen)
target_compile_options(recording_fuzz PUBLIC ${SAN} -fsanitize=fuzzer-no-link)

foreach(h c3d trc csv opensim plates)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_link_libraries(fuzz_${h} PRIVATE recording_fuzz)
  target_link_options(fuzz_${h} PRIVATE ${SAN} -fsanitize=fuzzer)
endforeach()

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
