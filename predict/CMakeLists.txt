# predict/: the predictive tasks (lifting, walking, tracking) and their studies, built on the engine and the devices.
bodytwin_library(bodytwin_predict DEPS bodytwin_devices bodytwin_ocp bodytwin_model)
# The tasks' dynamics run on ceres::Jet scalars (first derivatives for every
# shooting interval). A Jet's arithmetic is a few small fixed-size Eigen
# operations on its derivative part, and in these large functions GCC stops
# inlining them (perf: ~60 % of a walking solve in out-of-line 8-vector
# kernels). Eigen lets EIGEN_STRONG_INLINE be overridden: here it forces
# inlining, which halves the walking solve (bench/results/ocp_solves.md)
# with the same iterates. The functions stay semantically identical in
# every translation unit; only where they are inlined changes.
target_compile_definitions(bodytwin_predict PRIVATE "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
