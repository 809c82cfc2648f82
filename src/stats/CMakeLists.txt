# Statistics: aggregates with bootstrap intervals, probability of
# improvement and curve summaries (stats.h), for the run loop and studies.
add_library(qpole_stats stats.cc)
target_link_libraries(qpole_stats PUBLIC qpole_core)
target_link_libraries(qpole_all INTERFACE qpole_stats)
qpole_test(stats_test SOURCES stats_test.cc LIBS qpole_stats)

# The claims and their verdicts: the hypothesis tests, claims files, findings,
# the group-sequential looks and the verdict rules' simulated error rates.
add_library(qpole_verdicts hypothesis_tests.cc claims.cc findings.cc sequential.cc decide_plan.cc
            verdict_simulation.cc)
target_link_libraries(qpole_verdicts PUBLIC qpole_study_data qpole_sweep qpole_stats qpole_config
                      qpole_core PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_verdicts)
qpole_test(verdicts_test SOURCES findings_test.cc hypothesis_tests_test.cc
           verdict_simulation_test.cc
           LIBS qpole_verdicts)
