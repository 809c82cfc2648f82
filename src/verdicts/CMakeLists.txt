# The claims about studies and their verdicts: claims files, findings, the
# group-sequential looks and their plan (decide.json), and the verdict rules'
# simulated error rates. Above studies/: a claim is judged on a study
# directory's data (studies/study_data.h).
add_library(qpole_verdicts claims.cc findings.cc finding_text.cc judge_claim.cc judge_rate.cc sequential.cc decide_plan.cc verdict_simulation.cc)
target_link_libraries(qpole_verdicts PUBLIC qpole_study_data qpole_sweep qpole_stats qpole_config
                      qpole_core PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_verdicts)
qpole_test(verdicts_test SOURCES findings_test.cc verdict_simulation_test.cc LIBS qpole_verdicts)
