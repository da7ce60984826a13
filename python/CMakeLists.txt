# python/: the `bodytwin` Python package. A pybind11 extension `_bodytwin`
# (src/*.cpp) plus the pure-Python package bodytwin/, both placed in
# ${CMAKE_BINARY_DIR}/python/bodytwin/ so that PYTHONPATH=<build>/python makes
# `import bodytwin` work without installing anything (docs/python.md).
option(BODYTWIN_PYTHON "Build the Python bindings (needs pybind11-dev and python3-dev)" ON)
if(NOT BODYTWIN_PYTHON)
  return()
endif()
# Python first, so that pybind11 uses CMake's FindPython (the interpreter given
# by -DPython3_EXECUTABLE, e.g. Debian's /usr/bin/python3 that has numpy).
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "bodytwin: Python bindings skipped (python3-dev or pybind11-dev not found; scripts/install-deps)")
  return()
endif()

# FindPython's result is a variable of this folder; the tests (registered from
# tests/) run the same interpreter.
set(BODYTWIN_PYTHON_INTERPRETER "${Python3_EXECUTABLE}" CACHE INTERNAL "python3 the bindings are built for")
set(BODYTWIN_PYTHON_DIR "${CMAKE_BINARY_DIR}/python/bodytwin")
file(GLOB py_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
pybind11_add_module(_bodytwin MODULE ${py_srcs})
target_link_libraries(_bodytwin PRIVATE bodytwin_predict bodytwin_devices bodytwin_ocp bodytwin_identify bodytwin_calib
                                        bodytwin_model bodytwin_core)
set_target_properties(_bodytwin PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${BODYTWIN_PYTHON_DIR}")

# MRI inertia in a module of its own: it links OpenCV and PCL (bodytwin_mri),
# which `import bodytwin` must not load; bodytwin.mri_inertia imports it when called.
pybind11_add_module(_bodytwin_mri MODULE "${CMAKE_CURRENT_SOURCE_DIR}/src/mri/mri_module.cpp")
target_link_libraries(_bodytwin_mri PRIVATE bodytwin_mri bodytwin_model bodytwin_core)
set_target_properties(_bodytwin_mri PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${BODYTWIN_PYTHON_DIR}")

# The pure-Python part, copied beside the extension (re-copied when edited).
file(GLOB py_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bodytwin/*.py")
foreach(f ${py_files})
  get_filename_component(name "${f}" NAME)
  configure_file("${f}" "${BODYTWIN_PYTHON_DIR}/${name}" COPYONLY)
endforeach()

# Its pytest suites are registered from tests/CMakeLists.txt, after enable_testing().
