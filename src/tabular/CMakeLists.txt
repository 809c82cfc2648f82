add_library(qpole_tabular discretiser.cc q_learning.cc)
target_link_libraries(qpole_tabular PUBLIC qpole_trainer qpole_env qpole_config qpole_core)
target_link_libraries(qpole_all INTERFACE qpole_tabular)

qpole_test(tabular_test SOURCES discretiser_test.cc q_learning_test.cc LIBS qpole_tabular)
