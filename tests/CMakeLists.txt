find_package(GTest REQUIRED)
include(GoogleTest)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
bodytwin_test_suite(test_model model DEPS bodytwin_model)
bodytwin_test_suite(test_calib calib DEPS bodytwin_calib bodytwin_mri)
bodytwin_test_suite(test_identify identify DEPS bodytwin_identify)
bodytwin_test_suite(test_ocp ocp DEPS bodytwin_ocp)
bodytwin_test_suite(test_devices devices DEPS bodytwin_devices)
bodytwin_test_suite(test_predict predict DEPS bodytwin_predict
  ONE_PROCESS OcpLifting LiftingTracking
  FIRST OcpWalking.NoExoWalk* OcpLiftingCuff.*Converges*)
bodytwin_test_suite(test_apps apps DEPS bodytwin_predict bodytwin_model bodytwin_pipeline  # predict first: apps/CMakeLists.txt
  ONE_PROCESS ReportInBrowser PipelineRunExo
  FIRST CliOptimizeExo.CoarseWalk* PipelineExoskeleton.IsOptimizeExo* Batch.Slurm*)

# Independent oracle for the dynamics tests: orocos KDL's tree inverse
# dynamics on the URDF export (Debian liborocos-kdl-dev, libkdl-parser-dev).
# kdl_parser's .pc file requires ROS packages Debian does not ship as .pc, so
# the library is found directly.
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
foreach(suite test_model test_calib)  # test_calib: the scaled subjects' URDF
  if(TARGET ${suite})
    target_include_directories(${suite} PRIVATE ${KDL_PARSER_INCLUDE_DIR})
    target_link_libraries(${suite} PRIVATE ${KDL_PARSER_LIBRARY} PkgConfig::OROCOS_KDL)
  endif()
endforeach()

# The Python bindings' pytest suites, when the module is built (python/).
if(TARGET _bodytwin)
  add_subdirectory(${PROJECT_SOURCE_DIR}/python/tests ${CMAKE_BINARY_DIR}/python/tests)
endif()
