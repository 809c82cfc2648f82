add_library(qpole_agents dqn.cc)
target_link_libraries(qpole_agents PUBLIC qpole_trainer qpole_nn qpole_replay qpole_config qpole_env)
target_link_libraries(qpole_all INTERFACE qpole_agents)

qpole_test(dqn_test SOURCES dqn_test.cc LIBS qpole_agents)
