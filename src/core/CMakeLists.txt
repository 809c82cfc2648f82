add_library(qpole_core error.cc random.cc io.cc portable_math.cc csv.cc format.cc)
target_link_libraries(qpole_all INTERFACE qpole_core)
target_link_libraries(qpole_core PUBLIC Threads::Threads)
# Pcg64::Uniform (low + (high - low) * u) must round as numpy does: CartPole's
# reset states depend on it. Keep it unfused whatever the global flags say.
target_compile_options(qpole_core PRIVATE -ffp-contract=off -fno-fast-math)
# Pcg64::FillNormal's square roots without the errno test (no value changes).
set_source_files_properties(random.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)

qpole_test(core_test SOURCES random_test.cc io_test.cc portable_math_test.cc csv_test.cc format_test.cc LIBS qpole_core nlohmann_json::nlohmann_json)
