# pytest suites of the Python bindings, one ctest test per test_*.py (so ctest
# runs them in parallel), plus the C++ program that gives them reference values.
execute_process(COMMAND ${BODYTWIN_PYTHON_INTERPRETER} -c "import numpy, pytest" RESULT_VARIABLE py_test_deps OUTPUT_QUIET
                ERROR_QUIET)
if(NOT py_test_deps EQUAL 0)
  message(STATUS "bodytwin: Python tests skipped (${BODYTWIN_PYTHON_INTERPRETER} lacks numpy or pytest; Debian's "
                 "python3-numpy and python3-pytest serve -DPython3_EXECUTABLE=/usr/bin/python3)")
  return()
endif()

# The reference values computed by the C++ library alone (reference.cpp: dynamics,
# muscles, a recording, scaling, IK and ID, identification, an IPOPT solve).
add_executable(python_reference reference.cpp)
target_link_libraries(python_reference PRIVATE bodytwin_ocp bodytwin_identify bodytwin_calib bodytwin_model
                                               nlohmann_json::nlohmann_json)
bodytwin_glue_target(python_reference)

set(env
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    "BODYTWIN_DATA_DIR=${BODYTWIN_DATA_DIR}"
    "BODYTWIN_PYTHON_REFERENCE=$<TARGET_FILE:python_reference>"
    "BODYTWIN_CLI=$<TARGET_FILE:bodytwin>"
    "BODYTWIN_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp"
    # pytest's cache would be written into the source tree.
    "PYTHONDONTWRITEBYTECODE=1")
if(BODYTWIN_SANITIZE)
  # The extension is instrumented but python3 is not: the sanitizer runtime
  # must be loaded first. CPython keeps its allocations until exit, which
  # LeakSanitizer would report as leaks.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(runtime_name libclang_rt.asan-x86_64.so)
  else()
    set(runtime_name libasan.so)
  endif()
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime_name} OUTPUT_VARIABLE asan_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND env "LD_PRELOAD=${asan_runtime}" "ASAN_OPTIONS=detect_leaks=0")
endif()

file(GLOB test_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(f ${test_files})
  get_filename_component(name "${f}" NAME_WE)
  add_test(NAME python.${name} COMMAND ${BODYTWIN_PYTHON_INTERPRETER} -m pytest -q -p no:cacheprovider "${f}")
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
endforeach()

# The worked example of docs/python.md, so that the documented session keeps running.
file(GLOB examples CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/python/examples/*.py")
foreach(f ${examples})
  get_filename_component(name "${f}" NAME_WE)
  add_test(NAME python.example_${name} COMMAND ${BODYTWIN_PYTHON_INTERPRETER} -W ignore::UserWarning "${f}" "${BODYTWIN_DATA_DIR}"
                                               "${CMAKE_BINARY_DIR}/test-tmp/${name}.png")
  set_tests_properties(python.example_${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
endforeach()
