# experiment
add_library(qpole_stats stats.cc)
target_link_libraries(qpole_stats PUBLIC qpole_core)
target_link_libraries(qpole_all INTERFACE qpole_stats)
qpole_test(stats_test SOURCES stats_test.cc LIBS qpole_stats)

add_library(qpole_run run_config.cc run.cc progress.cc)
target_link_libraries(qpole_run PUBLIC qpole_tabular qpole_agents qpole_trainer qpole_stats qpole_figure
                      qpole_config nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_run)

# Studies: grid expansion, sweeps (parallel, resumable) and their summaries.
add_library(qpole_sweep loader_checks.cc study.cc sweep.cc aggregate.cc)
target_link_libraries(qpole_sweep PUBLIC qpole_run qpole_stats qpole_config qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_sweep)
qpole_test(sweep_test SOURCES study_test.cc sweep_test.cc aggregate_test.cc LIBS qpole_sweep)
qpole_test(presets_test SOURCES presets_test.cc LIBS qpole_run)
qpole_test(run_test SOURCES run_test.cc run_config_test.cc LIBS qpole_run)

# Reproducing the seed report: every study of configs/studies/ into one directory.
add_library(qpole_reproduce reproduce.cc)
target_link_libraries(qpole_reproduce PUBLIC qpole_sweep qpole_tune qpole_core nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(qpole_reproduce PRIVATE QPOLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(qpole_all INTERFACE qpole_reproduce)
qpole_test(reproduce_test SOURCES reproduce_test.cc LIBS qpole_reproduce)

# Tuning: random search with successive halving over sweeps (successive_halving.h,
# tune_space.h, tune.h).
add_library(qpole_tune successive_halving.cc tune_space.cc tune.cc tune_study.cc)
target_link_libraries(qpole_tune PUBLIC qpole_sweep qpole_figure qpole_config qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_tune)
qpole_test(tune_test SOURCES tune_test.cc LIBS qpole_tune)
qpole_test(tune_study_test SOURCES tune_study_test.cc LIBS qpole_tune qpole_reproduce)
