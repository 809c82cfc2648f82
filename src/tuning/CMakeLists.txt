# Tuning: random search with successive halving over sweeps
# (successive_halving.h, tune_space.h, tune.h).
add_library(qpole_tune successive_halving.cc tune_space.cc tune.cc)
target_link_libraries(qpole_tune PUBLIC qpole_sweep qpole_figure qpole_config qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_tune)
# tune_test also draws the tuning's report page (report/tune_report.h).
qpole_test(tune_test SOURCES tune_test.cc LIBS qpole_tune qpole_study_report)
