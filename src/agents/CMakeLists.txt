# agents: the DQN family as parts (config, target rule, exploration,
# Q-network, loss families) and the trainer that composes them.
add_library(qpole_agents dqn_config.cc exploration.cc q_network.cc td_target.cc learner.cc dqn.cc)
target_link_libraries(qpole_agents PUBLIC qpole_trainer qpole_nn qpole_replay qpole_config qpole_env)
target_link_libraries(qpole_all INTERFACE qpole_agents)

qpole_test(dqn_test SOURCES dqn_test.cc LIBS qpole_agents)
