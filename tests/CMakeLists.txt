# Whole-program tests of the qpole binary.
if(QPOLE_BUILD_TESTS)
  add_test(NAME cli_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:qpole> ${PROJECT_SOURCE_DIR})
endif()
if(QPOLE_BUILD_TESTS)
  add_test(NAME sweep_cli_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:qpole> ${PROJECT_SOURCE_DIR})
endif()
if(QPOLE_BUILD_TESTS)
  # Seeds chosen by the data: sweep and reproduce --decide, kill -9 and resume.
  add_test(NAME decide_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/decide_test.sh $<TARGET_FILE:qpole> ${PROJECT_SOURCE_DIR})
  set_tests_properties(decide_test PROPERTIES TIMEOUT 600)
endif()
if(QPOLE_BUILD_TESTS)
  add_test(NAME readme_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.sh $<TARGET_FILE:qpole> ${PROJECT_SOURCE_DIR})
endif()
if(QPOLE_BUILD_TESTS)
  add_test(NAME report_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:qpole> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/test-artifacts)
  # 42 s in a Release build; the instrumented qpole of the sanitizer stage
  # (a quick reproduction of 16 studies, then Chromium) went past 300 s on
  # the loaded 2-core machine.
  set_tests_properties(report_test PROPERTIES TIMEOUT 900)
endif()
if(QPOLE_BUILD_TESTS)
  # qpole judge on a CSV gives the verdict bytes of qpole report on a study
  # whose runs carry the same values (two tiny sweeps, then bad input).
  add_test(NAME judge_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/judge_test.sh $<TARGET_FILE:qpole> ${PROJECT_SOURCE_DIR})
  set_tests_properties(judge_test PROPERTIES TIMEOUT 300)
endif()
if(QPOLE_BUILD_TESTS)
  # Issue 10: every NN kernel this CPU runs writes the same bytes, and they
  # equal tests/data/run_checksums.txt (recorded on the development machine).
  add_test(NAME checksums_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/checksums.sh $<TARGET_FILE:qpole> ${PROJECT_SOURCE_DIR})
  set_tests_properties(checksums_test PROPERTIES TIMEOUT 600)
endif()

# The SLURM job-array and GNU parallel recipes of docs/statistics.md, for
# real (skipped, with the reason, where the daemons cannot run).
if(QPOLE_BUILD_TESTS)
  foreach(mode slurm parallel)
    add_test(NAME cluster_${mode}_test
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh ${mode} $<TARGET_FILE:qpole>
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties(cluster_${mode}_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
  endforeach()
endif()
if(QPOLE_BUILD_TESTS)
  add_test(NAME tune_cli_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tune_test.sh $<TARGET_FILE:qpole> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tune_cli_test PROPERTIES TIMEOUT 300)
  add_test(NAME tuned_preset_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tuned_preset_test.sh $<TARGET_FILE:qpole>
                   ${PROJECT_SOURCE_DIR} tabular)
  set_tests_properties(tuned_preset_test PROPERTIES TIMEOUT 300)
  add_test(NAME tuned_dqn_preset_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tuned_preset_test.sh $<TARGET_FILE:qpole>
                   ${PROJECT_SOURCE_DIR} dqn)
  set_tests_properties(tuned_dqn_preset_test PROPERTIES TIMEOUT 2400)
endif()
