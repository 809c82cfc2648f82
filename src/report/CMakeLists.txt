# The study report: figures per study, the seed report's findings, report.html.
add_library(qpole_study_report study_figures.cc report_config.cc study_report.cc seed_setup.cc findings_html.cc tune_report.cc animation.cc html.cc
            judge_values.cc)
target_link_libraries(qpole_study_report PUBLIC qpole_verdicts qpole_study_data qpole_tune qpole_sweep
                      qpole_agents qpole_nn qpole_env
                      qpole_render qpole_stats qpole_figure qpole_core
                      PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
# The version shown in reports: the git commit at configure time.
execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE QPOLE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE qpole_git_rc ERROR_QUIET)
if(NOT qpole_git_rc EQUAL 0 OR QPOLE_GIT_COMMIT STREQUAL "")
  set(QPOLE_GIT_COMMIT "unknown")
endif()
set_source_files_properties(study_report.cc PROPERTIES COMPILE_DEFINITIONS
  "QPOLE_GIT_COMMIT=\"${QPOLE_GIT_COMMIT}\";QPOLE_VERSION=\"${PROJECT_VERSION}\"")
target_link_libraries(qpole_all INTERFACE qpole_study_report)
qpole_test(study_report_test SOURCES study_report_test.cc study_figures_test.cc
           LIBS qpole_study_report)
# qpole judge's values file and its refusals (report/judge_values.h).
qpole_test(judge_values_test SOURCES judge_values_test.cc LIBS qpole_study_report)
