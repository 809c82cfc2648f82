# Jobs: what `qpole` and Python's qpole run, from request to outcome, above
# the library and below the two front-ends (docs/layout.md).
add_library(qpole_jobs job.cc train_job.cc policy_job.cc sweep_job.cc tune_job.cc reproduce_job.cc
            report_job.cc judge_job.cc decide.cc reproduce.cc tune_study.cc)
target_link_libraries(qpole_jobs PUBLIC qpole_study_report qpole_tune qpole_sweep qpole_run
                      qpole_core nlohmann_json::nlohmann_json)
target_link_libraries(qpole_all INTERFACE qpole_jobs)
qpole_test(reproduce_test SOURCES reproduce_test.cc LIBS qpole_jobs)
qpole_test(tune_study_test SOURCES tune_study_test.cc LIBS qpole_jobs)
qpole_test(jobs_test SOURCES jobs_test.cc LIBS qpole_jobs)
