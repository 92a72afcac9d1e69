# python/: the Python module `sabot` (python/sabot/, docs/python.md), a ctypes binding over the
# shared libraries. Built into BUILD/python/sabot (the sources, _layout.py made by layout.c
# from the public headers, _paths.py naming the build's libraries), installed into
# SABOT_PYTHON_INSTALL_DIR beside the libraries; tested by pytest (python/tests) under ctest.
# Needs SABOT_SHARED and a Python 3 interpreter: the system's /usr/bin/python3 where it exists
# (Debian's, with python3-numpy; set Python3_EXECUTABLE for another).
if(NOT SABOT_SHARED)
  message(STATUS "Python module: off (it needs the shared libraries, SABOT_SHARED)")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "Python module: off (no Python 3 interpreter found)")
  return()
endif()

set(SABOT_PY_BUILD ${CMAKE_BINARY_DIR}/python)
set(SABOT_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "Where the Python module is installed (relative: under the prefix; with the prefix /usr/local, on Debian's sys.path)")

# the sources, copied (configure_file: an edited source is copied again at the next build)
file(GLOB SABOT_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sabot/*.py)
foreach(src ${SABOT_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  configure_file(${src} ${SABOT_PY_BUILD}/sabot/${name} COPYONLY)
endforeach()

# _paths.py: the build tree's libraries here, the installed ones relative to the module there
set(SABOT_PY_PATHS_NOTE "This one: the build tree's libraries.")
file(RELATIVE_PATH SABOT_PY_LIBDIR ${SABOT_PY_BUILD}/sabot ${CMAKE_BINARY_DIR})
configure_file(_paths.py.in ${SABOT_PY_BUILD}/sabot/_paths.py @ONLY)
set(SABOT_PY_PATHS_NOTE "This one: the installed libraries, relative to the module.")
if(IS_ABSOLUTE "${SABOT_PYTHON_INSTALL_DIR}")
  file(RELATIVE_PATH SABOT_PY_LIBDIR ${SABOT_PYTHON_INSTALL_DIR}/sabot
       ${CMAKE_INSTALL_FULL_LIBDIR})
else()
  file(RELATIVE_PATH SABOT_PY_LIBDIR /${SABOT_PYTHON_INSTALL_DIR}/sabot /${CMAKE_INSTALL_LIBDIR})
endif()
configure_file(_paths.py.in ${CMAKE_BINARY_DIR}/python-install/_paths.py @ONLY)

# _layout.py: the structs as this compiler lays them out (layout.c includes only include/sabot/)
add_executable(sabot_py_layout layout.c)
target_include_directories(sabot_py_layout PRIVATE ${CMAKE_SOURCE_DIR}/include
                           ${CMAKE_BINARY_DIR}/include)
add_custom_command(OUTPUT ${SABOT_PY_BUILD}/sabot/_layout.py
                   COMMAND sabot_py_layout ${SABOT_PY_BUILD}/sabot/_layout.py
                   DEPENDS sabot_py_layout
                   COMMENT "Writing the Python module's struct layouts (_layout.py)")
add_custom_target(sabot_python ALL DEPENDS ${SABOT_PY_BUILD}/sabot/_layout.py
                  sabot_kernel_shared sabot_shared)

install(DIRECTORY ${SABOT_PY_BUILD}/sabot DESTINATION ${SABOT_PYTHON_INSTALL_DIR}
        PATTERN _paths.py EXCLUDE PATTERN __pycache__ EXCLUDE)
install(FILES ${CMAKE_BINARY_DIR}/python-install/_paths.py
        DESTINATION ${SABOT_PYTHON_INSTALL_DIR}/sabot)

# ---- the tests: pytest on python/tests, with the build's module and program ----
# Skipped (ctest's SKIP_RETURN_CODE), saying why, where they cannot run: under a sanitizer
# (a Python that is not built with ASan or TSan cannot load the instrumented libraries), or
# without numpy or pytest (python3-numpy, python3-pytest: scripts/install-deps.sh).
set(SABOT_PY_SKIP "")
if(SABOT_SANITIZE OR SABOT_TSAN)
  set(SABOT_PY_SKIP "the sanitizer build's libraries cannot be loaded by ${Python3_EXECUTABLE}")
else()
  foreach(mod numpy pytest)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${mod}" RESULT_VARIABLE _rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(NOT _rc EQUAL 0)
      set(SABOT_PY_SKIP "${Python3_EXECUTABLE} lacks ${mod} (Debian: python3-${mod})")
    endif()
  endforeach()
endif()
if(SABOT_PY_SKIP)
  message(STATUS "Python module tests: skipped (${SABOT_PY_SKIP})")
  add_test(NAME python_module COMMAND sh -c "echo 'python_module skipped: $0'; exit 77"
           "${SABOT_PY_SKIP}")
else()
  message(STATUS "Python module: ${SABOT_PY_BUILD}/sabot, tests by ${Python3_EXECUTABLE}")
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()
set_tests_properties(python_module PROPERTIES SKIP_RETURN_CODE 77 LABELS "python;slow"
  ENVIRONMENT "PYTHONPATH=${SABOT_PY_BUILD};SABOT_SOURCE_DIR=${CMAKE_SOURCE_DIR};SABOT_CLI=$<TARGET_FILE:sabot_cli>;PYTHONDONTWRITEBYTECODE=1")
