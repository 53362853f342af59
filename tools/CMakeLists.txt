# tools: executables. They parse flags and call pipeline (and io for single-file tools).
file(GLOB FOOTFALL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/footfall/*.cpp)
add_executable(footfall ${FOOTFALL_CLI_SOURCES})
target_link_libraries(footfall PRIVATE footfall_pipeline footfall_io footfall_core
                                       CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(footfall PRIVATE FOOTFALL_VERSION="${PROJECT_VERSION}")
footfall_target_settings(footfall)

add_subdirectory(python)

if(FOOTFALL_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
