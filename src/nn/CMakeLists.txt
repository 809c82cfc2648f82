# nn: the multilayer perceptron, losses and optimisers of the DQN agents.
add_library(qpole_nn mlp.cc optimizer.cc noisy_mlp.cc q_head.cc categorical.cc)
target_link_libraries(qpole_nn PUBLIC qpole_core Eigen3::Eigen)
target_link_libraries(qpole_all INTERFACE qpole_nn)
# Lets std::sqrt in the Adam loop vectorise; changes no value (errno only; no fast-math flags).
set_source_files_properties(optimizer.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)

qpole_test(mlp_test SOURCES mlp_test.cc LIBS qpole_nn)
qpole_test(loss_test SOURCES loss_test.cc LIBS qpole_nn)
qpole_test(optimizer_test SOURCES optimizer_test.cc LIBS qpole_nn)
