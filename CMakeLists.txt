cmake_minimum_required(VERSION 3.25)
project(footfall VERSION 0.1.0 LANGUAGES CXX)

option(FOOTFALL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FOOTFALL_BUILD_BENCHMARKS "Build the Google Benchmark programs (never run by CTest)" OFF)
option(FOOTFALL_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(FOOTFALL_WERROR "Treat warnings as errors" OFF)
set(FOOTFALL_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
set(FOOTFALL_REGRESSION_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of real mocap clips used by opt-in tests (skipped when absent)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Dependencies: Debian packages only. tools/install-deps.sh installs every one.
macro(footfall_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "Footfall needs ${pkg}: install the Debian package '${debian}' "
                        "(or run tools/install-deps.sh)")
  endif()
endmacro()
footfall_require(Eigen3 libeigen3-dev CONFIG)
footfall_require(TBB libtbb-dev CONFIG)
footfall_require(OpenEXR libopenexr-dev CONFIG)
footfall_require(Imath libopenexr-dev CONFIG)
footfall_require(yaml-cpp libyaml-cpp-dev CONFIG)
footfall_require(nlohmann_json nlohmann-json3-dev CONFIG)
footfall_require(CLI11 libcli11-dev CONFIG)
footfall_require(fmt libfmt-dev CONFIG)
footfall_require(FastFloat libfast-float-dev CONFIG)
footfall_require(OpenSSL libssl-dev)
# libdeflate and libzip through pkg-config: Debian 12's libdeflate ships no CMake config,
# and its libzip CMake config also requires the zipcmp, zipmerge and ziptool programs,
# which libzip-dev does not install.
footfall_require(PkgConfig pkg-config)
pkg_check_modules(libdeflate QUIET IMPORTED_TARGET libdeflate)
if(NOT libdeflate_FOUND)
  message(FATAL_ERROR "Footfall needs libdeflate: install the Debian package 'libdeflate-dev' "
                      "(or run tools/install-deps.sh)")
endif()
pkg_check_modules(LIBZIP QUIET IMPORTED_TARGET libzip)
if(NOT LIBZIP_FOUND)
  message(FATAL_ERROR "Footfall needs libzip: install the Debian package 'libzip-dev' (or run tools/install-deps.sh)")
endif()
if(FOOTFALL_BUILD_TESTS)
  footfall_require(GTest libgtest-dev CONFIG)
endif()
if(FOOTFALL_BUILD_BENCHMARKS)
  footfall_require(benchmark libbenchmark-dev CONFIG)
endif()

# Per-target settings, applied through this function only.
function(footfall_target_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false positives from inlined std::string code at -O3 (GCC bug 105329).
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-stringop-overflow)
  endif()
  if(FOOTFALL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(FOOTFALL_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${FOOTFALL_SANITIZE} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${FOOTFALL_SANITIZE})
  endif()
  if(FOOTFALL_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # Coverage feedback for libFuzzer from the libraries too, not only the fuzz target.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

message(STATUS "Footfall ${PROJECT_VERSION}: build type ${CMAKE_BUILD_TYPE}")
message(STATUS "  tests=${FOOTFALL_BUILD_TESTS} benchmarks=${FOOTFALL_BUILD_BENCHMARKS} "
               "fuzzers=${FOOTFALL_BUILD_FUZZERS} werror=${FOOTFALL_WERROR} "
               "sanitize='${FOOTFALL_SANITIZE}'")
message(STATUS "  regression data: ${FOOTFALL_REGRESSION_DATA}")

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(pipeline)
add_subdirectory(tools)
if(FOOTFALL_BUILD_TESTS OR FOOTFALL_BUILD_BENCHMARKS OR FOOTFALL_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()
