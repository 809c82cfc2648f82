add_library(qpole_core error.cc random.cc io.cc)
target_link_libraries(qpole_all INTERFACE qpole_core)
target_link_libraries(qpole_core PUBLIC Threads::Threads)

# Tests: random_test.cc, io_test.cc (added with the tests).
