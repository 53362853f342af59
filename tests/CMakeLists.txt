include(GoogleTest)

if(FOOTFALL_BUILD_TESTS)
  # One GoogleTest binary per library; the test tree mirrors the source tree.
  function(footfall_test_binary name folder)
    file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
    if(NOT sources)
      return()
    endif()
    add_executable(${name} ${sources})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE
      FOOTFALL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FOOTFALL_SHARED_DATA="${FOOTFALL_REGRESSION_DATA}"
      FOOTFALL_BINARY_DIR="${PROJECT_BINARY_DIR}")
    footfall_target_settings(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "FOOTFALL_EXE=$<TARGET_FILE:footfall>")
  endfunction()

  footfall_test_binary(footfall_core_tests core footfall_core footfall_io)
  footfall_test_binary(footfall_io_tests io footfall_io footfall_core)
  # The BVH writer's geometry is checked against assimp's importer where libassimp-dev is
  # installed (tests/io/bvh/bvh_assimp_geometry_test.cpp skips without it).
  find_package(assimp CONFIG QUIET)
  if(TARGET footfall_io_tests AND assimp_FOUND)
    target_link_libraries(footfall_io_tests PRIVATE assimp::assimp)
    target_compile_definitions(footfall_io_tests PRIVATE FOOTFALL_HAVE_ASSIMP=1)
  endif()
  footfall_test_binary(footfall_pipeline_tests pipeline footfall_pipeline footfall_io footfall_core)
  footfall_test_binary(footfall_tools_tests tools footfall_pipeline footfall_io footfall_core)
  if(TARGET footfall_pipeline_tests OR TARGET footfall_io_tests)
    foreach(t footfall_io_tests footfall_pipeline_tests footfall_tools_tests)
      if(TARGET ${t})
        add_dependencies(${t} footfall)
      endif()
    endforeach()
  endif()

  # Every public header compiles on its own.
  file(GLOB_RECURSE public_headers CONFIGURE_DEPENDS
       RELATIVE ${PROJECT_SOURCE_DIR}
       ${PROJECT_SOURCE_DIR}/core/*.h ${PROJECT_SOURCE_DIR}/io/*.h ${PROJECT_SOURCE_DIR}/pipeline/*.h)
  set(header_check_sources)
  foreach(h ${public_headers})
    string(MAKE_C_IDENTIFIER ${h} id)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
    file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${h}\"\n#include \"${h}\"\n")
    list(APPEND header_check_sources ${src})
  endforeach()
  add_library(footfall_header_check OBJECT ${header_check_sources})
  target_include_directories(footfall_header_check PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(footfall_header_check PRIVATE footfall_core Eigen3::Eigen TBB::tbb
                        OpenEXR::OpenEXR yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
  footfall_target_settings(footfall_header_check)

  # core/ stays pure: std and Eigen only.
  add_test(NAME layering.core_is_pure
           COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)

  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt)
    add_subdirectory(tools)
  endif()
  add_subdirectory(cluster)

  # The Python package (tools/python), where it is built: pytest on tests/python, against
  # the package in the build tree.
  if(TARGET footfall_python)
    execute_process(COMMAND ${FOOTFALL_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE no_pytest
                    OUTPUT_QUIET ERROR_QUIET)
    if(no_pytest)
      message(STATUS "  python tests: skipped (install python3-pytest for ${FOOTFALL_PYTHON_EXECUTABLE})")
    else()
      add_test(NAME python.pytest
               COMMAND ${FOOTFALL_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
      set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT
        "PYTHONPATH=${FOOTFALL_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;FOOTFALL_EXE=$<TARGET_FILE:footfall>;FOOTFALL_SOURCE_DIR=${PROJECT_SOURCE_DIR};FOOTFALL_BINARY_DIR=${PROJECT_BINARY_DIR}")
    endif()
  endif()
endif()

if(FOOTFALL_BUILD_FUZZERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
if(FOOTFALL_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
