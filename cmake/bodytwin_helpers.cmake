# bodytwin_library(NAME folder DEPS ...): one static library per code folder.
# Sources are the folder's *.cpp (every file in the folder belongs to it, so new
# files need no CMake edits; re-run cmake after adding one, or rely on
# CONFIGURE_DEPENDS).
function(bodytwin_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;EXCLUDE" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  foreach(ex ${ARG_EXCLUDE})
    list(FILTER srcs EXCLUDE REGEX "${ex}")
  endforeach()
  if(NOT srcs)
    # A folder whose first sources have not landed yet: headers only.
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# bodytwin_test_suite(NAME folder DEPS ...): one GoogleTest executable per tests/
# sub-folder, built from all its *.cpp, each TEST registered with ctest.
function(bodytwin_test_suite name dir)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp")
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    BODYTWIN_DATA_DIR="${BODYTWIN_DATA_DIR}"
    BODYTWIN_EXE="$<TARGET_FILE:bodytwin>"
    BODYTWIN_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  add_dependencies(${name} bodytwin)
  # The pipeline's MRI step runs the helper program beside `bodytwin`
  # (apps/pipeline/helper_program.hpp); a test binary lives elsewhere.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900
    ENVIRONMENT "BODYTWIN_HELPER_DIR=${CMAKE_BINARY_DIR}/apps")
endfunction()
