# Studies: grid expansion (study.h), sweeps (parallel, resumable: sweep.h)
# and their summaries (aggregate.h), with the loaders' shared checks and
# where the project's own files are.
add_library(qpole_sweep loader_checks.cc study.cc sweep.cc aggregate.cc project_paths.cc)
target_link_libraries(qpole_sweep PUBLIC qpole_run qpole_stats qpole_config qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# project_paths.cc falls back to the source tree qpole was built from.
set_source_files_properties(project_paths.cc PROPERTIES COMPILE_DEFINITIONS
  "QPOLE_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
target_link_libraries(qpole_all INTERFACE qpole_sweep)
qpole_test(sweep_test SOURCES study_test.cc sweep_test.cc aggregate_test.cc LIBS qpole_sweep)

# A study directory as its readers see it: study.json, summary.json and each
# finished run's summary.json (study_data.h), for the verdicts and the report.
add_library(qpole_study_data study_data.cc)
target_link_libraries(qpole_study_data PUBLIC qpole_sweep qpole_figure qpole_config qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_study_data)
