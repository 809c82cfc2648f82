# The run loop: run configs (run_config.h), one run from config to run
# directory and its policies (run.h), the progress display and Execution
# (progress.h).
add_library(qpole_run run_config.cc run.cc progress.cc)
target_link_libraries(qpole_run PUBLIC qpole_tabular qpole_agents qpole_trainer qpole_stats qpole_figure
                      qpole_config nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_run)
qpole_test(presets_test SOURCES presets_test.cc LIBS qpole_run)
qpole_test(run_test SOURCES run_test.cc run_config_test.cc LIBS qpole_run)
