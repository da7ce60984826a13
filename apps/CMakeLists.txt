# apps/: the `bodytwin` command-line program. Every apps/*.cpp is one
# subcommand that registers itself (see command_registry.hpp), so the sources
# are compiled straight into the executable (no static library that could drop
# the registrars). The engine behind `bodytwin run`/`batch` is the library in
# pipeline/ (tests link it).
add_subdirectory(pipeline)
file(GLOB app_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(bodytwin ${app_srcs})
# bodytwin_predict first: the model's templates (crba, nonlinear effects, …
# on ceres::Jet) are instantiated both in predict, with Eigen's kernels forced
# inline (predict/CMakeLists.txt), and in ocp; the linker keeps the first
# copy it meets, and predict's makes the whole-body solves 1.7× faster.
target_link_libraries(bodytwin PRIVATE bodytwin_predict bodytwin_pipeline bodytwin_model bodytwin_calib bodytwin_identify bodytwin_ocp bodytwin_devices CLI11::CLI11 Threads::Threads)
target_compile_definitions(bodytwin PRIVATE BODYTWIN_VERSION="${PROJECT_VERSION}")

# bodytwin-mri: the MRI helper program beside `bodytwin` (apps/mri/), the only
# program linking OpenCV and PCL; `bodytwin mri-inertia` and the pipeline's MRI
# step run it (apps/pipeline/helper_program.hpp). Same main, its own commands.
file(GLOB mri_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/mri/*.cpp")
add_executable(bodytwin-mri ${mri_srcs} main.cpp command_registry.cpp)
target_link_libraries(bodytwin-mri PRIVATE bodytwin_mri bodytwin_calib bodytwin_model CLI11::CLI11)
target_compile_definitions(bodytwin-mri PRIVATE BODYTWIN_VERSION="${PROJECT_VERSION}")
# `bodytwin mri-inertia` and the MRI step need the helper: building bodytwin builds both.
add_dependencies(bodytwin bodytwin-mri)
bodytwin_glue_target(bodytwin)
bodytwin_glue_target(bodytwin-mri)
# `cmake --install` puts both programs in one folder, where bodytwin finds its helper.
install(TARGETS bodytwin bodytwin-mri RUNTIME DESTINATION bin)
