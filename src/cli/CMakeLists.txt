add_executable(qpole main.cc sweep_commands.cc)
target_link_libraries(qpole PRIVATE qpole_sweep qpole_run qpole_env CLI11::CLI11 nlohmann_json::nlohmann_json)
