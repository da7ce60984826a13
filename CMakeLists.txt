cmake_minimum_required(VERSION 3.22)
# C is declared because find_package(PCL) pulls VTK, whose MPI target needs it.
project(bodytwin VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BODYTWIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BODYTWIN_TESTS "Build the GoogleTest suites" ON)
option(BODYTWIN_BENCH "Build the Google Benchmark programs" ON)
option(BODYTWIN_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)

if(BODYTWIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen switches to its hand-made aligned allocator (Memory.h
  # checks __SANITIZE_ADDRESS__), while the uninstrumented Debian PCL/Ceres
  # libraries use plain malloc: an Eigen buffer allocated inside PCL and freed
  # in our code then reads a header that is not there. glibc's and ASan's malloc
  # both return 16-byte aligned memory on x86_64, which is all Eigen needs
  # without AVX, so every translation unit keeps the system allocator.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Where tests and the demo find the shipped sample data.
set(BODYTWIN_DATA_DIR "${PROJECT_SOURCE_DIR}/data")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
# IPOPT through pkg-config: it adds -DHAVE_CSTDDEF, which its headers need.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)

include(cmake/bodytwin_helpers.cmake)

add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(calib)
add_subdirectory(identify)
add_subdirectory(ocp)
add_subdirectory(devices)
add_subdirectory(predict)
add_subdirectory(apps)
add_subdirectory(python)

if(BODYTWIN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BODYTWIN_BENCH)
  add_subdirectory(bench)
endif()
