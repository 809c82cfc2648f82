add_library(qpole_core error.cc random.cc io.cc)
target_link_libraries(qpole_all INTERFACE qpole_core)
target_link_libraries(qpole_core PUBLIC Threads::Threads)

qpole_test(core_test SOURCES random_test.cc io_test.cc LIBS qpole_core nlohmann_json::nlohmann_json)
