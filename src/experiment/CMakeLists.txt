# experiment
add_library(qpole_run run_config.cc run.cc progress.cc)
target_link_libraries(qpole_run PUBLIC qpole_tabular qpole_agents qpole_trainer qpole_stats qpole_figure
                      qpole_config nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_run)

# Studies: grid expansion, sweeps (parallel, resumable) and their summaries.
add_library(qpole_sweep loader_checks.cc study.cc sweep.cc aggregate.cc project_paths.cc)
target_link_libraries(qpole_sweep PUBLIC qpole_run qpole_stats qpole_config qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# project_paths.cc falls back to the source tree qpole was built from.
set_source_files_properties(project_paths.cc PROPERTIES COMPILE_DEFINITIONS
  "QPOLE_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
target_link_libraries(qpole_all INTERFACE qpole_sweep)
qpole_test(sweep_test SOURCES study_test.cc sweep_test.cc aggregate_test.cc LIBS qpole_sweep)
qpole_test(presets_test SOURCES presets_test.cc LIBS qpole_run)
qpole_test(run_test SOURCES run_test.cc run_config_test.cc LIBS qpole_run)

# Tuning: random search with successive halving over sweeps (successive_halving.h,
# tune_space.h, tune.h).
add_library(qpole_tune successive_halving.cc tune_space.cc tune.cc)
target_link_libraries(qpole_tune PUBLIC qpole_sweep qpole_figure qpole_config qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_tune)
# tune_test also draws the tuning's report page (report/tune_report.h).
qpole_test(tune_test SOURCES tune_test.cc LIBS qpole_tune qpole_study_report)

# A study directory as its readers see it: study.json, summary.json and each
# finished run's summary.json (study_data.h), for the verdicts and the report.
add_library(qpole_study_data study_data.cc)
target_link_libraries(qpole_study_data PUBLIC qpole_sweep qpole_figure qpole_config qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_study_data)
