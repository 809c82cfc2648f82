# replay: experience replay buffers of the DQN agents.
add_library(qpole_replay replay_buffer.cc)
target_link_libraries(qpole_replay PUBLIC qpole_core Eigen3::Eigen)
target_link_libraries(qpole_all INTERFACE qpole_replay)

qpole_test(replay_buffer_test SOURCES replay_buffer_test.cc LIBS qpole_replay)
qpole_test(n_step_test SOURCES n_step_test.cc LIBS qpole_replay)
