# CTest runs of the footfall CLI on bundled data (data/), including runs expected to fail.
set(FOOTFALL_CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
file(MAKE_DIRECTORY ${FOOTFALL_CLI_OUT})
set(clip ${PROJECT_SOURCE_DIR}/data/cmu-bvh/16_05.bvh)

# footfall_cli_test(NAME CODE REGEX [FILE path] ARGS ...)
function(footfall_cli_test name code regex)
  cmake_parse_arguments(T "" "FILE" "ARGS" ${ARGN})
  string(REPLACE ";" "|" args "${T_ARGS}")  # run_expect.cmake splits at |
  set(extra)
  if(T_FILE)
    set(extra -DEXPECT_FILE=${T_FILE})
  endif()
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:footfall> "-DARGS=${args}" -DEXPECT_CODE=${code}
                   "-DEXPECT_REGEX=${regex}" ${extra} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake)
endfunction()

footfall_cli_test(retarget_bundled_clip 0 "retargeted against the scaled source.*distorted [0-9]+"
                  FILE ${FOOTFALL_CLI_OUT}/16_05_table1.json
                  ARGS retarget ${clip} --target paper-table1 -o ${FOOTFALL_CLI_OUT}/16_05_table1.bvh
                       --stats ${FOOTFALL_CLI_OUT}/16_05_table1.json)
set_tests_properties(cli.retarget_bundled_clip PROPERTIES FIXTURES_SETUP retarget_output)
footfall_cli_test(stats_of_result_against_source 0 "against the scaled source.*scale 0\\.6[0-9]*.*distorted [0-9]+"
                  ARGS stats ${FOOTFALL_CLI_OUT}/16_05_table1.bvh --reference ${clip})
set_tests_properties(cli.stats_of_result_against_source PROPERTIES FIXTURES_REQUIRED retarget_output)
footfall_cli_test(stats_of_source 0 "own distortion.*distorted [0-9]+" ARGS stats ${clip})
footfall_cli_test(retarget_inline_spec 0 "scale 0\\.[0-9]+"
                  ARGS retarget ${clip} --target thigh=0.195m,shin=0.341m,uniform=0.6 --method root-scale
                       -o ${FOOTFALL_CLI_OUT}/16_05_inline.bvh)
footfall_cli_test(retarget_bad_target_spec_exits_2 2 "--target: unknown segment 'tail'"
                  ARGS retarget ${clip} --target tail=2 -o ${FOOTFALL_CLI_OUT}/never.bvh)
footfall_cli_test(retarget_unknown_preset_exits_2 2 "--target: unknown target 'giant'"
                  ARGS retarget ${clip} --target giant -o ${FOOTFALL_CLI_OUT}/never.bvh)
footfall_cli_test(retarget_bad_method_exits_2 2 "--method must be one of copy, root-scale, limb-vector"
                  ARGS retarget ${clip} --target uniform-60 --method ik -o ${FOOTFALL_CLI_OUT}/never.bvh)
footfall_cli_test(retarget_missing_file_exits_1 1 "no_such_clip\\.bvh.*error"
                  ARGS retarget ${PROJECT_SOURCE_DIR}/data/no_such_clip.bvh --target uniform-60
                       -o ${FOOTFALL_CLI_OUT}/never.bvh)
footfall_cli_test(inspect_bundled_clip 0 "16_05\\.bvh.*joints: 31.*left leg: LeftUpLeg"
                  ARGS inspect ${clip})
footfall_cli_test(inspect_bad_file_names_it 1 "bad_number\\.bvh:[0-9]+:[0-9]+: error"
                  ARGS inspect ${PROJECT_SOURCE_DIR}/tests/data/bvh/bad/bad_number.bvh)
add_test(NAME cli.retarget_output_paths_stdout_links_fifos_devices_folders
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:footfall> -DCLIP=${clip}
                 -DDIR=${FOOTFALL_CLI_OUT}/write_safety -P ${CMAKE_CURRENT_SOURCE_DIR}/write_safety.cmake)

# GoogleTest runs of the CLI (tests/tools/*_test.cpp) are the footfall_tools_tests binary
# of tests/CMakeLists.txt.

# A full disk (a small tmpfs the script mounts; skipped without root): clear errors, a
# manifest that agrees with the disk, and an incremental run that recovers.
add_test(NAME cli.run_full_disk_then_incremental_recovers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.sh $<TARGET_FILE:footfall> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.run_full_disk_then_incremental_recovers PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# footfall diff and footfall report on two runs of data/, the second with one input damaged
# and one target changed (tests/tools/nightly_test.py). The browser test renders report.html
# with headless chromium and is skipped (exit 77) where chromium or python3-openimageio is
# not installed. The tests share the two runs, so they hold one lock.
if(FOOTFALL_PYTHON_EXECUTABLE)
  set(nightly_python ${FOOTFALL_PYTHON_EXECUTABLE})
else()
  find_program(nightly_python NAMES python3)
endif()
if(nightly_python)
  foreach(part setup diff html browser)
    add_test(NAME cli.nightly_${part}
             COMMAND ${nightly_python} ${CMAKE_CURRENT_SOURCE_DIR}/nightly_test.py $<TARGET_FILE:footfall>
                     ${PROJECT_SOURCE_DIR} ${FOOTFALL_CLI_OUT}/nightly ${part})
    set_tests_properties(cli.nightly_${part} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                         RESOURCE_LOCK footfall_nightly_runs)
    if(part STREQUAL "setup")
      set_tests_properties(cli.nightly_${part} PROPERTIES FIXTURES_SETUP nightly_runs)
    else()
      set_tests_properties(cli.nightly_${part} PROPERTIES FIXTURES_REQUIRED nightly_runs)
    endif()
  endforeach()
endif()

# Progress lines when stderr is not a terminal, --log-json, and Ctrl-C then the printed
# resume command (tests/tools/progress_test.py).
find_program(footfall_progress_python NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(footfall_progress_python)
  add_test(NAME cli.run_progress_log_json_and_interrupt_resume
           COMMAND ${footfall_progress_python} ${CMAKE_CURRENT_SOURCE_DIR}/progress_test.py $<TARGET_FILE:footfall>
                   ${PROJECT_SOURCE_DIR} ${FOOTFALL_CLI_OUT}/progress)
  set_tests_properties(cli.run_progress_log_json_and_interrupt_resume PROPERTIES TIMEOUT 600)
endif()
