# nn: the multilayer perceptron, losses and optimisers of the DQN agents.
# Everything is compiled for baseline x86-64 except the kernels in kernels/,
# one translation unit per instruction set, chosen at run time (kernel.h).
add_library(qpole_nn mlp.cc optimizer.cc kernel.cc kernels/gemm_generic.cc
            noisy_mlp.cc q_head.cc categorical.cc exp_array.cc kernels/exp_array_generic.cc)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(qpole_nn PRIVATE kernels/gemm_avx2.cc kernels/gemm_avx512.cc)
  set_source_files_properties(kernels/gemm_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(kernels/gemm_avx512.cc PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma")
  target_sources(qpole_nn PRIVATE kernels/exp_array_avx2.cc kernels/exp_array_avx512.cc)
  set_source_files_properties(kernels/exp_array_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(kernels/exp_array_avx512.cc PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma")
  target_compile_definitions(qpole_nn PRIVATE QPOLE_NN_X86_KERNELS=1)
endif()
# Measurement only: every kernel multiplies and adds separately instead of
# fusing (the design choice of dense_kernel.h, measured in docs/performance.md).
option(QPOLE_NN_UNFUSED "NN kernels: separate multiply and add (benchmark comparison only)" OFF)
if(QPOLE_NN_UNFUSED)
  target_compile_definitions(qpole_nn PRIVATE QPOLE_NN_UNFUSED=1)
endif()
target_link_libraries(qpole_nn PUBLIC qpole_core Eigen3::Eigen)
target_link_libraries(qpole_all INTERFACE qpole_nn)
# Lets std::sqrt in the Adam loop and in the noise scale f(x) vectorise;
# changes no value (errno only; no fast-math flags).
set_source_files_properties(optimizer.cc noisy_mlp.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)

qpole_test(mlp_test SOURCES mlp_test.cc LIBS qpole_nn)
qpole_test(loss_test SOURCES loss_test.cc LIBS qpole_nn)
qpole_test(optimizer_test SOURCES optimizer_test.cc LIBS qpole_nn)
qpole_test(noisy_mlp_test SOURCES noisy_mlp_test.cc LIBS qpole_nn)
qpole_test(q_head_test SOURCES q_head_test.cc LIBS qpole_nn)
qpole_test(categorical_test SOURCES categorical_test.cc LIBS qpole_nn)
qpole_test(exp_array_test SOURCES exp_array_test.cc LIBS qpole_nn)
# Run by hand (not a test: about a minute): ExpArray against Exp on all 2^32
# float bit patterns, every kernel.
if(QPOLE_BUILD_TESTS)
  add_executable(exp_array_exhaustive exp_array_exhaustive.cc)
  target_link_libraries(exp_array_exhaustive PRIVATE qpole_nn Threads::Threads)
endif()
