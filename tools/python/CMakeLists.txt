# tools/python: the `footfall` Python package (docs/python.md). A pybind11 extension
# module, footfall._footfall, over pipeline, io and core, plus the package's .py files.
#
# Built when pybind11 and the Debian interpreter's headers and numpy are found; otherwise
# a status line says what to install and the C++ build goes on without it. The Debian
# interpreter /usr/bin/python3 is named explicitly: a pyenv or venv python3 earlier on
# PATH has none of the Debian packages (pass -DPython3_EXECUTABLE= to use another).
option(FOOTFALL_BUILD_PYTHON "Build the Python package (when pybind11, Python 3 headers and numpy are found)" ON)
set(FOOTFALL_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Folder below the install prefix that receives the footfall package")
if(NOT FOOTFALL_BUILD_PYTHON)
  message(STATUS "  python: off (FOOTFALL_BUILD_PYTHON=OFF)")
  return()
endif()
if(FOOTFALL_SANITIZE OR FOOTFALL_BUILD_FUZZERS)
  # An instrumented module does not load into the uninstrumented interpreter.
  message(STATUS "  python: skipped in sanitizer and fuzzer builds")
  return()
endif()

if(NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "  python: skipped (needs ${Python3_EXECUTABLE} with its headers and numpy, and pybind11: "
                 "install the Debian packages python3-dev python3-numpy pybind11-dev, or run tools/install-deps.sh)")
  return()
endif()

# The package in the build tree: build/<preset>/python/footfall/, importable with
# PYTHONPATH=build/<preset>/python.
set(FOOTFALL_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "Build-tree folder holding the footfall package")
set(FOOTFALL_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "The interpreter the package is built for")

file(GLOB FOOTFALL_PYTHON_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
pybind11_add_module(footfall_python MODULE NO_EXTRAS ${FOOTFALL_PYTHON_BINDINGS})
target_link_libraries(footfall_python PRIVATE footfall_pipeline footfall_io footfall_core)
target_compile_definitions(footfall_python PRIVATE FOOTFALL_VERSION="${PROJECT_VERSION}")
footfall_target_settings(footfall_python)
set_target_properties(footfall_python PROPERTIES
  OUTPUT_NAME _footfall
  LIBRARY_OUTPUT_DIRECTORY ${FOOTFALL_PYTHON_DIR}/footfall)
# The static libraries end up inside a shared object: position-independent code. Their
# symbols stay inside the module (no clash with another extension that links the same).
set_target_properties(footfall_core footfall_io footfall_pipeline PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_options(footfall_python PRIVATE -Wl,--exclude-libs,ALL)

file(GLOB FOOTFALL_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/footfall/*.py)
foreach(py ${FOOTFALL_PYTHON_FILES})
  get_filename_component(name ${py} NAME)
  configure_file(${py} ${FOOTFALL_PYTHON_DIR}/footfall/${name} COPYONLY)
endforeach()

install(TARGETS footfall_python LIBRARY DESTINATION ${FOOTFALL_PYTHON_INSTALL_DIR}/footfall)
install(FILES ${FOOTFALL_PYTHON_FILES} DESTINATION ${FOOTFALL_PYTHON_INSTALL_DIR}/footfall)
message(STATUS "  python: ${Python3_EXECUTABLE} (${Python3_VERSION}), package in ${FOOTFALL_PYTHON_DIR}, "
               "installs to <prefix>/${FOOTFALL_PYTHON_INSTALL_DIR}")
