# env: CartPole (Gymnasium-exact), its batched form, and the golden-trajectory verifier.
add_library(qpole_env cartpole.cc vector_cartpole.cc golden.cc)
target_link_libraries(qpole_env PUBLIC qpole_core Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
# The physics must match Gymnasium bit for bit: never fuse multiply-adds and
# never relax IEEE semantics, whatever the global flags say. Target options
# come after the directory's on the command line, so these win.
target_compile_options(qpole_env PRIVATE -ffp-contract=off -fno-fast-math)
target_link_libraries(qpole_all INTERFACE qpole_env)

qpole_test(env_test SOURCES cartpole_test.cc golden_test.cc vector_cartpole_test.cc
           LIBS qpole_env nlohmann_json::nlohmann_json)
