# Statistics, numbers in and numbers out: aggregates with bootstrap
# intervals, probability of improvement, curve summaries (stats.h) and the
# hypothesis tests the verdicts use (hypothesis_tests.h).
add_library(qpole_stats stats.cc hypothesis_tests.cc)
target_link_libraries(qpole_stats PUBLIC qpole_core)
target_link_libraries(qpole_all INTERFACE qpole_stats)
qpole_test(stats_test SOURCES stats_test.cc hypothesis_tests_test.cc LIBS qpole_stats)
