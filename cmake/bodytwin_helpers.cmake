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

# bodytwin_test_suite(NAME folder DEPS ... [ONE_PROCESS suites...] [FIRST tests...]):
# one GoogleTest executable per tests/ sub-folder, built from all its *.cpp,
# each TEST registered with ctest (its own process).
# - ONE_PROCESS: gtest suites whose tests share an expensive SetUpTestSuite (a
#   solve, a pipeline run); each runs as one ctest test, so it is paid once.
# - FIRST: gtest patterns of the longest tests. They get a high COST so that
#   ctest starts them first and the other core is not left idle at the end (a
#   fresh build has no measured costs yet; later runs use the measured ones).
function(bodytwin_test_suite name dir)
  cmake_parse_arguments(ARG "" "" "DEPS;ONE_PROCESS;FIRST" ${ARGN})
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
  set(props TIMEOUT 900 ENVIRONMENT "BODYTWIN_HELPER_DIR=${CMAKE_BINARY_DIR}/apps")
  set(apart "")
  foreach(suite ${ARG_ONE_PROCESS})
    add_test(NAME ${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    set_tests_properties(${suite} PROPERTIES ${props} COST 100)
    list(APPEND apart "${suite}.*")
  endforeach()
  if(ARG_FIRST)
    string(REPLACE ";" ":" first "${ARG_FIRST}")
    gtest_discover_tests(${name} TEST_FILTER "${first}" DISCOVERY_TIMEOUT 120 PROPERTIES ${props} COST 1000)
    list(APPEND apart ${ARG_FIRST})
  endif()
  string(REPLACE ";" ":" apart "${apart}")
  if(apart)
    gtest_discover_tests(${name} TEST_FILTER "-${apart}" DISCOVERY_TIMEOUT 120 PROPERTIES ${props})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES ${props})
  endif()
endfunction()

# bodytwin_glue_target(TARGET): in the sanitizer build, compiles TARGET's own
# sources at -O0. For the command-line glue (apps/*.cpp: option parsing, file
# writing), whose run time is negligible next to the libraries it calls (those
# keep -O1), this takes a third of the -O1 compile time under ASan+UBSan, and
# the checks are the same. (The pipeline library is not glue in this sense: at
# -O0 its JSON and report work made the pipeline tests ~20 % slower.)
function(bodytwin_glue_target target)
  if(BODYTWIN_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()
