# agents: the DQN family as parts (config, target rule, exploration,
# Q-network, loss families) and the trainer that composes them.
add_library(qpole_agents dqn_config.cc exploration.cc lr_schedule.cc q_network.cc td_target.cc learner.cc dqn.cc)
target_link_libraries(qpole_agents PUBLIC qpole_trainer qpole_nn qpole_replay qpole_config qpole_env)
target_link_libraries(qpole_all INTERFACE qpole_agents)

# heap_shift.cc replaces operator new in this binary only (see its header).
qpole_test(dqn_test SOURCES dqn_test.cc ${PROJECT_SOURCE_DIR}/src/core/heap_shift.cc LIBS qpole_agents)
qpole_test(rainbow_test SOURCES rainbow_test.cc LIBS qpole_agents)
qpole_test(lr_schedule_test SOURCES lr_schedule_test.cc LIBS qpole_agents)
