# Fuzz targets (docs/ci.md says how CI runs them).
#
# With -DQPOLE_FUZZ=ON (clang, see scripts/fuzz.sh) each target becomes a
# libFuzzer binary fuzz_<name>. Otherwise, with tests on, each becomes
# fuzz_replay_<name>, run by CTest on its seed corpus (fuzz/corpus/<name>/)
# and its regression inputs (fuzz/regressions/<name>/, every input that ever
# made a target fail). Each spec: "name:lib1,lib2".
set(QPOLE_FUZZ_TARGETS
  "run_config:qpole_run"
  "study:qpole_sweep"
  "claims:qpole_verdicts"
  "report_config:qpole_study_report"
  "golden:qpole_env"
  "csv:qpole_sweep"
  "checkpoint:qpole_agents,qpole_tabular")

foreach(spec ${QPOLE_FUZZ_TARGETS})
  string(REPLACE ":" ";" parts "${spec}")
  list(GET parts 0 name)
  list(GET parts 1 libs)
  string(REPLACE "," ";" libs "${libs}")
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cc)
  if(QPOLE_FUZZ)
    add_executable(fuzz_${name} ${src})
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  elseif(QPOLE_BUILD_TESTS)
    add_executable(fuzz_replay_${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cc)
    target_link_libraries(fuzz_replay_${name} PRIVATE ${libs})
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${inputs})
  endif()
endforeach()
