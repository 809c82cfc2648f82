add_executable(qpole main.cc interrupt.cc sweep_commands.cc tune_commands.cc report_commands.cc judge_commands.cc render_commands.cc)
target_link_libraries(qpole PRIVATE qpole_jobs qpole_study_report qpole_tune qpole_sweep qpole_run qpole_render qpole_env CLI11::CLI11 nlohmann_json::nlohmann_json)
