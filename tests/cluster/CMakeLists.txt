# The cluster scripts of configs/cluster/ (docs/cluster.md): a private single-node Slurm runs
# slurm-array.sh and its merge must equal a single run; the Kubernetes manifest must parse and
# run the same command lines. Each skips (exit 77) when its Debian package is missing
# (slurm-wlm, python3-yaml) unless FOOTFALL_CI=1, as in .ci/run.
find_program(FOOTFALL_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FOOTFALL_SYSTEM_PYTHON3)
  message(STATUS "  cluster tests: skipped (no /usr/bin/python3)")
  return()
endif()
add_test(NAME cluster.k8s_indexed_job_runs_the_slurm_command_lines
         COMMAND ${FOOTFALL_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/k8s_job_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster.k8s_indexed_job_runs_the_slurm_command_lines PROPERTIES SKIP_RETURN_CODE 77
                     LABELS cluster TIMEOUT 60)
# Under the sanitizers footfall runs too slowly for the Slurm test's budget; the shards and
# the merge themselves are tested there by the Merge tests of footfall_tools_tests.
if(NOT FOOTFALL_SANITIZE)
  add_test(NAME cluster.slurm_array_4_shards_merged_equal_a_single_run
           COMMAND ${FOOTFALL_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.py
                   $<TARGET_FILE:footfall> ${PROJECT_SOURCE_DIR})
  # Alone: its daemons and shards want the machine's cores, and it keeps to ~60 s.
  set_tests_properties(cluster.slurm_array_4_shards_merged_equal_a_single_run PROPERTIES SKIP_RETURN_CODE 77
                       LABELS cluster TIMEOUT 120 RUN_SERIAL TRUE)
endif()
