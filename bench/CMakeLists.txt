# Each NAME_bench.cc is one Google Benchmark program. Benchmarks are not tests:
# run them by hand (see docs/performance.md).
find_package(benchmark REQUIRED)
file(GLOB QPOLE_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${QPOLE_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE qpole_all benchmark::benchmark)
endforeach()
target_compile_definitions(train_bench PRIVATE QPOLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Not a Google Benchmark program: the verdict rules' error rates by simulation.
add_executable(verdict_sim verdict_sim.cc)
target_link_libraries(verdict_sim PRIVATE qpole_all)
