cmake_minimum_required(VERSION 3.18)
project(rfcorr VERSION 0.1.0 LANGUAGES C CXX)

# The library lives in common/ (one folder per topic), every stages/main_<name>.cpp becomes the executable
# rfcorr-<name>, every tests/**/*.cpp joins one Catch2 binary whose test cases ctest lists one by one.
# Files are globbed so that adding a module, a stage or a test needs no edit here.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
# The dense kernels (Lanczos re-orthogonalisation, blocked nearest-neighbour search, GEMM-based distance
# tiles) run about 3x faster with AVX2 and FMA; x86-64-v3 (Haswell, 2013, and later) has
# both. Set -DRFCORR_ARCH= (empty) for an older processor.
set(RFCORR_ARCH "x86-64-v3" CACHE STRING "Target instruction set for -march (empty: the compiler's default)")
if(RFCORR_ARCH)
  add_compile_options(-march=${RFCORR_ARCH})
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RFCORR_BUILD_TESTS "Build the test suite" ON)
set(RFCORR_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared datasets (with their unpack script); tests that need real shapes are skipped when absent")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CGAL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)

# The Python module (python/) links the library into a shared object, so the library is then compiled as
# position-independent code (below); -fno-semantic-interposition keeps the inlining of -fPIE (the default),
# so the stages compute what they computed before (checked bit for bit against a build without it).
option(RFCORR_PYTHON "Build the Python module rfcorr when pybind11 is found" ON)
if(RFCORR_PYTHON)
  # Debian's interpreter, for which python3-pybind11, numpy and scipy are packaged (another python3 may come
  # first on PATH); -DPython3_EXECUTABLE=... picks another.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    add_compile_options($<$<STREQUAL:$<TARGET_PROPERTY:NAME>,rfcorr_common>:-fno-semantic-interposition>)
  else()
    message(STATUS "rfcorr: no pybind11 or Python 3 development files: the Python module is not built")
    set(RFCORR_PYTHON OFF)
  endif()
endif()

file(GLOB_RECURSE RFCORR_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/common/*.cpp)
add_library(rfcorr_common STATIC ${RFCORR_COMMON_SOURCES})
target_include_directories(rfcorr_common PUBLIC ${CMAKE_SOURCE_DIR}/common ${SPECTRA_INCLUDE_DIR}
                           ${CHOLMOD_INCLUDE_DIR} ${HDF5_INCLUDE_DIRS})
# Eigen's own OpenMP GEMM is off: on small-by-tall products (k x n times n x k, every functional map) it
# was 150x slower than one thread on a loaded 2-core machine (1.4 s against 9 ms, TOSCA cat, k = 20); the
# library parallelises its own loops where the work is large enough.
target_compile_definitions(rfcorr_common PUBLIC RFCORR_VERSION="${PROJECT_VERSION}" ${HDF5_DEFINITIONS}
                           EIGEN_DONT_PARALLELIZE)
target_link_libraries(rfcorr_common PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
                      ${HDF5_C_LIBRARIES} CGAL::CGAL PkgConfig::MATIO ${CHOLMOD_LIBRARY}
                      ${SUITESPARSE_CONFIG_LIBRARY})
target_compile_options(rfcorr_common PRIVATE -Wall -Wextra)
if(RFCORR_PYTHON)
  set_target_properties(rfcorr_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

file(GLOB RFCORR_STAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/stages/main_*.cpp)
set(RFCORR_STAGES "")
foreach(src ${RFCORR_STAGE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "main_" "" name ${name})
  string(REPLACE "_" "-" name ${name})
  add_executable(rfcorr-${name} ${src})
  target_link_libraries(rfcorr-${name} PRIVATE rfcorr_common)
  target_compile_options(rfcorr-${name} PRIVATE -Wall -Wextra)
  set_target_properties(rfcorr-${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  list(APPEND RFCORR_STAGES rfcorr-${name})
endforeach()
# `cmake --install build --prefix P` puts the stages into P/bin (component "stages"); pip install . packs the
# same components into a wheel (python/wheel_backend.py).
include(GNUInstallDirs)
install(TARGETS ${RFCORR_STAGES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT stages)
add_custom_target(rfcorr_stages DEPENDS ${RFCORR_STAGES})

# Experiment tools (experiments/*/main_*.cpp): not part of the normal build, built on demand by name, e.g.
# cmake --build build --target rfcorr-remesh-dataset (experiments/remesh/README.md); the pieces they share
# (experiments/tools) and the discretisation variants form one library. The test suite builds
# rfcorr-discretise-dataset, which its end-to-end discretisation test runs.
add_library(rfcorr_experiment_tools STATIC EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/experiments/tools/dataset_tools.cpp
            ${CMAKE_SOURCE_DIR}/experiments/discretise/variants.cpp)
target_include_directories(rfcorr_experiment_tools PUBLIC ${CMAKE_SOURCE_DIR}/experiments)
target_link_libraries(rfcorr_experiment_tools PUBLIC rfcorr_common)
target_compile_options(rfcorr_experiment_tools PRIVATE -Wall -Wextra)
foreach(tool remesh discretise)
  add_executable(rfcorr-${tool}-dataset EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/experiments/${tool}/main_${tool}_dataset.cpp)
  target_link_libraries(rfcorr-${tool}-dataset PRIVATE rfcorr_experiment_tools)
  target_compile_options(rfcorr-${tool}-dataset PRIVATE -Wall -Wextra)
  # Beside, not in, bin/: bin/ holds the stages, and the tests run every rfcorr-* found there as a stage.
  set_target_properties(rfcorr-${tool}-dataset PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/experiments)
endforeach()

if(RFCORR_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  file(GLOB_RECURSE RFCORR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(rfcorr_tests ${RFCORR_TEST_SOURCES})
  target_link_libraries(rfcorr_tests PRIVATE rfcorr_common rfcorr_experiment_tools Catch2::Catch2)
  target_include_directories(rfcorr_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(rfcorr_tests PRIVATE
    RFCORR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    RFCORR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    RFCORR_EXPERIMENTS_DIR="${CMAKE_BINARY_DIR}/experiments"
    RFCORR_TEST_DATA_DIR="${CMAKE_BINARY_DIR}/data"
    RFCORR_TEST_TMP_DIR="${CMAKE_BINARY_DIR}/test-tmp")
  if(RFCORR_STAGES)
    add_dependencies(rfcorr_tests ${RFCORR_STAGES})
  endif()
  add_dependencies(rfcorr_tests rfcorr-discretise-dataset)
  # Real shapes come from the shared datasets, unpacked into the build folder once (the shared copy may be
  # read-only); without them the tests that need them print RFCORR-SKIP and ctest counts them as skipped.
  add_test(NAME data.unpack
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/unpack-test-data.sh ${RFCORR_SHARED_DATA} ${CMAKE_BINARY_DIR}/data)
  set_tests_properties(data.unpack PROPERTIES FIXTURES_SETUP test_data SKIP_REGULAR_EXPRESSION "RFCORR-SKIP")
  catch_discover_tests(rfcorr_tests TEST_SPEC "~[slow]"
    PROPERTIES FIXTURES_REQUIRED test_data SKIP_REGULAR_EXPRESSION "RFCORR-SKIP" TIMEOUT 900)
  # The tests tagged [slow] (skipped unless RFCORR_SLOW_TESTS=1) take up to half an hour on a loaded machine:
  # their own entry, with a timeout of an hour (a test's TIMEOUT property overrides ctest --timeout).
  cmake_policy(SET CMP0110 NEW)  # a test name with spaces and parentheses, as Catch2's own
  add_test(NAME "tosca-quick's results are the recorded ones (with RFCORR_SLOW_TESTS=1)" COMMAND rfcorr_tests "[slow]")
  set_tests_properties("tosca-quick's results are the recorded ones (with RFCORR_SLOW_TESTS=1)" PROPERTIES
    FIXTURES_REQUIRED test_data SKIP_REGULAR_EXPRESSION "RFCORR-SKIP" TIMEOUT 3600)
endif()

# three.js for rfcorr-colorize --html, fetched from the npm registry by scripts/install-deps.sh into the
# git-ignored .deps/npm; copied into the build so that the page is self-contained and opens offline.
set(RFCORR_THREE_JS "${CMAKE_SOURCE_DIR}/.deps/npm/node_modules/three/build/three.cjs" CACHE FILEPATH
    "three.js (CommonJS build) inlined into rfcorr-colorize --html pages")
if(EXISTS "${RFCORR_THREE_JS}")
  configure_file("${RFCORR_THREE_JS}" "${CMAKE_BINARY_DIR}/share/rfcorr/three.cjs" COPYONLY)
  install(FILES "${CMAKE_BINARY_DIR}/share/rfcorr/three.cjs" DESTINATION ${CMAKE_INSTALL_DATADIR}/rfcorr COMPONENT stages)
  # Only the file that reads it sees the path, so that moving the build recompiles one file.
  set_source_files_properties(${CMAKE_SOURCE_DIR}/common/eval/colorize_html.cpp PROPERTIES
                              COMPILE_DEFINITIONS RFCORR_THREE_JS="${CMAKE_BINARY_DIR}/share/rfcorr/three.cjs")
else()
  message(STATUS "rfcorr: ${RFCORR_THREE_JS} not found (scripts/install-deps.sh fetches it): no --html viewer")
endif()

if(RFCORR_PYTHON)
  add_subdirectory(python)
endif()
