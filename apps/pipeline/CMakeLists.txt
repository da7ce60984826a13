# apps/pipeline/: the engine and steps of `bodytwin run`, the report and batch
# runs, as a library so tests can drive it directly.
bodytwin_library(bodytwin_pipeline DEPS bodytwin_model bodytwin_calib bodytwin_identify bodytwin_ocp bodytwin_devices bodytwin_predict
  yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
# report_assets.cpp embeds these files with .incbin: rebuild when they change.
set(report_assets "${PROJECT_SOURCE_DIR}/apps/report_assets")
target_compile_definitions(bodytwin_pipeline PRIVATE BODYTWIN_REPORT_ASSETS="${report_assets}")
set_source_files_properties(report_assets.cpp PROPERTIES
  OBJECT_DEPENDS "${report_assets}/three-urdf.min.js;${report_assets}/viewer.js")
