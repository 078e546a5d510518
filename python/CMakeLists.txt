# The Python module rfcorr: the compiled part _rfcorr (python/bindings/*.cpp over rfcorr_common) and the package's
# Python files, put together in build/python/rfcorr, so that `PYTHONPATH=build/python python3 -c "import
# rfcorr"` works right after the build (README "Python").
file(GLOB RFCORR_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
pybind11_add_module(_rfcorr MODULE ${RFCORR_BINDING_SOURCES})
target_link_libraries(_rfcorr PRIVATE rfcorr_common)
target_compile_options(_rfcorr PRIVATE -Wall -Wextra)
set(RFCORR_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set_target_properties(_rfcorr PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RFCORR_PYTHON_DIR}/rfcorr)

file(GLOB RFCORR_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rfcorr/*.py)
foreach(f ${RFCORR_PY_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${RFCORR_PYTHON_DIR}/rfcorr/${name} COPYONLY)
endforeach()

# `cmake --install build --component python --prefix P` puts the package into P/RFCORR_PYTHON_INSTALL_DIR/rfcorr
# (pip install . takes it from there into the wheel, python/wheel_backend.py).
set(RFCORR_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "where cmake --install puts the Python package rfcorr, relative to the prefix")
install(TARGETS _rfcorr LIBRARY DESTINATION ${RFCORR_PYTHON_INSTALL_DIR}/rfcorr COMPONENT python)
install(FILES ${RFCORR_PY_FILES} DESTINATION ${RFCORR_PYTHON_INSTALL_DIR}/rfcorr COMPONENT python)
# write_viewer's three.js, found through RFCORR_THREE_JS, which the package sets to its own copy.
if(EXISTS "${CMAKE_BINARY_DIR}/share/rfcorr/three.cjs")
  install(FILES "${CMAKE_BINARY_DIR}/share/rfcorr/three.cjs" DESTINATION ${RFCORR_PYTHON_INSTALL_DIR}/rfcorr
          COMPONENT python)
endif()

if(RFCORR_BUILD_TESTS)
  # One ctest test per pytest file (they run side by side under -j2); a test that cannot run here (no
  # Chromium) prints RFCORR-SKIP in pytest's skip summary (-rs) and ctest counts it as skipped.
  file(GLOB RFCORR_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t ${RFCORR_PY_TESTS})
    get_filename_component(name ${t} NAME_WE)
    string(REPLACE "test_" "" name ${name})
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${t})
    set_tests_properties(python.${name} PROPERTIES
      SKIP_REGULAR_EXPRESSION "RFCORR-SKIP" TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${RFCORR_PYTHON_DIR};RFCORR_BIN_DIR=${CMAKE_BINARY_DIR}/bin;RFCORR_SOURCE_DIR=${CMAKE_SOURCE_DIR};RFCORR_TEST_TMP_DIR=${CMAKE_BINARY_DIR}/test-tmp/python;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  # The one-call tosca-quick (RFCORR_SLOW_TESTS=1) is the whole experiment; skipped at once otherwise.
  if(TEST python.onecall)
    set_tests_properties(python.onecall PROPERTIES TIMEOUT 3600)
  endif()
endif()
