# One Google Benchmark program per bench/*.cpp, named after the file.
find_package(benchmark REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # bodytwin_predict first, as apps/CMakeLists.txt says why.
  target_link_libraries(${name} PRIVATE bodytwin_predict bodytwin_model bodytwin_calib bodytwin_mri bodytwin_identify bodytwin_ocp bodytwin_devices benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE BODYTWIN_DATA_DIR="${BODYTWIN_DATA_DIR}" BODYTWIN_EXE="$<TARGET_FILE:bodytwin>")
endforeach()
add_dependencies(bench_cli_startup bodytwin)
