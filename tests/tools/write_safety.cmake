# footfall retarget's output paths: "-" is standard output, a symbolic link is written
# through, a FIFO, a device behind a link and a directory are refused and left as they were.
#   cmake -DEXE=<footfall> -DCLIP=<bvh> -DDIR=<fresh folder> -P write_safety.cmake
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})

# run(<expected code> <args>...): runs footfall retarget CLIP --target uniform-60 <args> in
# DIR; sets out and err.
macro(run code)
  execute_process(COMMAND ${EXE} retarget ${CLIP} --target uniform-60 ${ARGN} WORKING_DIRECTORY ${DIR}
                  RESULT_VARIABLE got OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT got STREQUAL "${code}")
    message(FATAL_ERROR "retarget ${ARGN}: exit ${got}, expected ${code}\n${out}${err}")
  endif()
endmacro()
function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what} does not match '${regex}':\n${text}")
  endif()
endfunction()

# -o -: the BVH on stdout, the summary on stderr, no file named "-".
run(0 -o -)
expect_match("${out}" "^HIERARCHY\nROOT " "stdout of -o -")
expect_match("${err}" "retargeted against the scaled source" "stderr of -o -")
if(EXISTS ${DIR}/-)
  message(FATAL_ERROR "-o - wrote a file named '-'")
endif()
# --stats -: the JSON on stdout.
run(0 --stats - -o ${DIR}/x.bvh -q)
expect_match("${out}" "^{\n \"clip\": " "stdout of --stats -")
string(JSON scale GET "${out}" scale)
if(NOT EXISTS ${DIR}/x.bvh)
  message(FATAL_ERROR "--stats - with -o x.bvh did not write x.bvh")
endif()
run(2 --stats - -o -)
expect_match("${err}" "only one of -o and --stats may be '-'" "stderr of two -")

# A symbolic link: written through, and still a link.
file(WRITE ${DIR}/real.bvh "old")
file(CREATE_LINK real.bvh ${DIR}/link.bvh SYMBOLIC)
run(0 -o link.bvh -q)
if(NOT IS_SYMLINK ${DIR}/link.bvh)
  message(FATAL_ERROR "-o link.bvh replaced the symbolic link")
endif()
file(READ ${DIR}/real.bvh real LIMIT 9)
expect_match("${real}" "^HIERARCHY" "the link's target")

# A FIFO: refused, still a FIFO.
execute_process(COMMAND mkfifo ${DIR}/pipe RESULT_VARIABLE made)
if(NOT made EQUAL 0)
  message(FATAL_ERROR "mkfifo failed")
endif()
run(1 -o pipe -q)
expect_match("${err}" "pipe:.*FIFO" "stderr for a FIFO")
execute_process(COMMAND test -p ${DIR}/pipe RESULT_VARIABLE still_fifo)
if(NOT still_fifo EQUAL 0)
  message(FATAL_ERROR "-o pipe replaced the FIFO")
endif()

# A character device behind a link (so no version of the code can replace /dev/null).
file(CREATE_LINK /dev/null ${DIR}/null.bvh SYMBOLIC)
run(1 -o null.bvh -q)
expect_match("${err}" "character device" "stderr for a device")
if(NOT IS_SYMLINK ${DIR}/null.bvh)
  message(FATAL_ERROR "-o null.bvh replaced the symbolic link")
endif()

# A directory: refused with the reason, never "Success".
file(MAKE_DIRECTORY ${DIR}/folder.bvh)
run(1 -o folder.bvh -q)
expect_match("${err}" "folder.bvh: error: .*directory" "stderr for a directory")
if(err MATCHES "Success")
  message(FATAL_ERROR "the error lost its reason:\n${err}")
endif()
file(GLOB leftovers ${DIR}/*.tmp-*)
if(leftovers)
  message(FATAL_ERROR "temporary files left: ${leftovers}")
endif()
file(REMOVE_RECURSE ${DIR})
message(STATUS "write safety checks passed")
