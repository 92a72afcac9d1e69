# sabot: sabot-petal trajectory kernel, optimizer and command-line program.
cmake_minimum_required(VERSION 3.18)
project(sabot VERSION 0.1.0 LANGUAGES C)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SABOT_WERROR "Treat warnings as errors" OFF)
option(SABOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SABOT_TSAN "Build with ThreadSanitizer (scripts/tsan.sh)" OFF)
option(SABOT_COVERAGE "Build with gcov line coverage (scripts/coverage.sh)" OFF)
if(SABOT_SANITIZE AND SABOT_TSAN)
  message(FATAL_ERROR "SABOT_SANITIZE and SABOT_TSAN cannot be combined (ASan and TSan exclude each other)")
endif()

add_compile_options(-Wall -Wextra)
if(SABOT_WERROR)
  add_compile_options(-Werror)
endif()
if(SABOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SABOT_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(SABOT_COVERAGE)
  add_compile_options(--coverage)
  add_link_options(--coverage)
endif()
add_compile_definitions(_POSIX_C_SOURCE=200809L _XOPEN_SOURCE=700 _DEFAULT_SOURCE SABOT_VERSION="${PROJECT_VERSION}")

# ---- dependencies (Debian packages; see scripts/install-deps.sh) ----
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(NLopt CONFIG QUIET)
if(NOT TARGET NLopt::nlopt)
  pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
  add_library(NLopt::nlopt ALIAS PkgConfig::NLOPT)
endif()
find_package(SUNDIALS 6 CONFIG REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
# GSL: the Sobol sequence and the normal quantile of src/robust (robust design, docs/robust.md).
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
# PLplot through pkg-config: its CMake config is broken on Debian 12.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

# ---- the libraries, one a layer (include/sabot/ holds the public headers only) ----
#   sabot_kernel  src/core, src/physics, src/kernel: design files, geometry, gas dynamics, loads,
#                 trajectories (libyaml, SUNDIALS; no JSON, NLopt, MPI or PLplot)
#   sabot         src/io, src/opt, src/campaign, src/robust: run outputs, objectives, the NLopt
#                 driver, campaigns, robust design (jansson, NLopt, GSL, pthreads, optional MPI)
#                 over sabot_kernel
#   sabot_plot    src/plot, src/report: figures from the outputs (PLplot) and the HTML report
#                 over sabot
#   app/          the command-line program `sabot` and its benchmarks
include(GNUInstallDirs)
macro(sabot_sources var)
  set(${var})
  foreach(dir ${ARGN})
    file(GLOB _s CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${dir}/*.c)
    list(APPEND ${var} ${_s})
  endforeach()
endmacro()
sabot_sources(SABOT_KERNEL_SOURCES core physics kernel)
sabot_sources(SABOT_LIB_SOURCES io opt campaign robust)
sabot_sources(SABOT_PLOT_SOURCES plot report)
# MPI (optional): src/campaign/mpi_*.c spread `sabot campaign` over the ranks of an MPI job.
list(FILTER SABOT_LIB_SOURCES EXCLUDE REGEX "/mpi_[^/]*\\.c$")
option(SABOT_MPI "Build MPI support when MPI is found" ON)
if(SABOT_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
if(SABOT_MPI AND MPI_C_FOUND)
  message(STATUS "MPI found (${MPI_C_VERSION}): sabot campaign runs under mpirun")
  file(GLOB SABOT_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/campaign/mpi_*.c)
  list(APPEND SABOT_LIB_SOURCES ${SABOT_MPI_SOURCES})
endif()

# The version a program can ask for (include/sabot/version.h, generated; sb_version()).
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/include/sabot/version.h @ONLY)
set(SABOT_PUBLIC_INCLUDE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                         $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# Each layer is compiled once, position-independent and with hidden visibility, into an object
# library; the static library and (SABOT_SHARED) the shared one are made of the same objects.
# Only the functions include/sabot/ declares with SB_API (export.h) leave a shared library
# (scripts/check-symbols.sh checks it). The shared libraries' soname carries the version:
# libsabot_kernel.so.MAJOR.MINOR while the major version is 0 (a minor release may break the
# ABI then), libsabot_kernel.so.MAJOR from 1.0 on.
option(SABOT_SHARED "Build shared libraries beside the static ones" ON)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(SABOT_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(SABOT_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
# sabot_layer(NAME SOURCES <files> PUBLIC <libs> PRIVATE <libs>): NAME (static), NAME_shared
# (SABOT_SHARED; file name libNAME.so), from the objects of NAME_objects.
function(sabot_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE;SHARED_PUBLIC" ${ARGN})
  add_library(${name}_objects OBJECT ${L_SOURCES})
  target_include_directories(${name}_objects PUBLIC ${SABOT_PUBLIC_INCLUDE}
                             PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${name}_objects PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  add_library(${name} STATIC $<TARGET_OBJECTS:${name}_objects>)
  target_include_directories(${name} PUBLIC ${SABOT_PUBLIC_INCLUDE})
  target_link_libraries(${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  if(SABOT_SHARED)
    add_library(${name}_shared SHARED $<TARGET_OBJECTS:${name}_objects>)
    set_target_properties(${name}_shared PROPERTIES OUTPUT_NAME ${name}
                          VERSION ${PROJECT_VERSION} SOVERSION ${SABOT_SOVERSION})
    target_include_directories(${name}_shared PUBLIC ${SABOT_PUBLIC_INCLUDE})
    target_link_libraries(${name}_shared PUBLIC ${L_SHARED_PUBLIC} PRIVATE ${L_PRIVATE})
  endif()
endfunction()

set(SABOT_KERNEL_DEPS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense
                      SUNDIALS::sunmatrixdense m)
sabot_layer(sabot_kernel SOURCES ${SABOT_KERNEL_SOURCES} PUBLIC ${SABOT_KERNEL_DEPS}
            SHARED_PUBLIC ${SABOT_KERNEL_DEPS} PRIVATE PkgConfig::YAML)

set(SABOT_LIB_PUBLIC Threads::Threads)
if(SABOT_MPI AND MPI_C_FOUND)
  list(APPEND SABOT_LIB_PUBLIC MPI::MPI_C)
endif()
set(SABOT_LIB_SHARED_PUBLIC ${SABOT_LIB_PUBLIC})
if(SABOT_SHARED)
  list(APPEND SABOT_LIB_SHARED_PUBLIC sabot_kernel_shared)
endif()
sabot_layer(sabot SOURCES ${SABOT_LIB_SOURCES} PUBLIC sabot_kernel ${SABOT_LIB_PUBLIC}
            SHARED_PUBLIC ${SABOT_LIB_SHARED_PUBLIC}
            PRIVATE NLopt::nlopt PkgConfig::JANSSON PkgConfig::YAML PkgConfig::GSL)
if(SABOT_MPI AND MPI_C_FOUND)
  foreach(t sabot_objects sabot)
    target_compile_definitions(${t} PUBLIC SABOT_HAVE_MPI=1)
  endforeach()
  if(SABOT_SHARED)
    target_compile_definitions(sabot_shared PUBLIC SABOT_HAVE_MPI=1)
  endif()
endif()

set(SABOT_PLOT_SHARED_PUBLIC)
if(SABOT_SHARED)
  set(SABOT_PLOT_SHARED_PUBLIC sabot_shared)
endif()
sabot_layer(sabot_plot SOURCES ${SABOT_PLOT_SOURCES} PUBLIC sabot
            SHARED_PUBLIC ${SABOT_PLOT_SHARED_PUBLIC} PRIVATE PkgConfig::PLPLOT PkgConfig::JANSSON)
# The commit the build comes from, for the report's provenance (sb_report_commit): written at
# every build by cmake/commit.cmake, rewritten only when it changed.
set(SABOT_COMMIT_H ${CMAKE_BINARY_DIR}/generated/sabot_commit.h)
add_custom_target(sabot_commit_id
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${SABOT_COMMIT_H}
          -P ${CMAKE_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${SABOT_COMMIT_H} COMMENT "sabot_commit.h: the build's commit" VERBATIM)
add_dependencies(sabot_plot_objects sabot_commit_id)
target_include_directories(sabot_plot_objects PRIVATE ${CMAKE_BINARY_DIR}/generated)

# src/core's internals (files, YAML, key tables, output sets, numbers) serve every layer, but
# only the public functions leave libsabot_kernel.so: the upper shared libraries carry their own
# hidden copy of the core objects they use (an archive of them linked with --exclude-libs; core
# holds no state, so the copies cannot disagree). Every shared library is linked with
# --no-undefined, so a use of another layer's internals fails when the library is built, not
# when a program links it.
if(SABOT_SHARED)
  add_library(sabot_core_pic STATIC
              $<FILTER:$<TARGET_OBJECTS:sabot_kernel_objects>,INCLUDE,/src/core/>)
  target_link_libraries(sabot_core_pic PRIVATE PkgConfig::YAML)
  foreach(t sabot_shared sabot_plot_shared)
    # libsabot_kernel.so first: the public functions come from it, not from the archive
    target_link_libraries(${t} PRIVATE sabot_kernel_shared sabot_core_pic)
    target_link_options(${t} PRIVATE -Wl,--exclude-libs,$<TARGET_FILE_NAME:sabot_core_pic>)
  endforeach()
  if(NOT SABOT_SANITIZE AND NOT SABOT_TSAN AND NOT SABOT_COVERAGE)
    foreach(t sabot_kernel_shared sabot_shared sabot_plot_shared)
      target_link_options(${t} PRIVATE -Wl,--no-undefined)
    endforeach()
  endif()
endif()

# The program uses the public interface only, as a front end built against the installed tree
# would (scripts/test.sh builds it so): its include path is app/ and the libraries' public one
# (include/ and the generated sabot/version.h), never src/, so an internal header does not
# compile here.
file(GLOB SABOT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.c)
add_executable(sabot_cli ${SABOT_APP_SOURCES})
set_target_properties(sabot_cli PROPERTIES OUTPUT_NAME sabot)
target_include_directories(sabot_cli PRIVATE ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(sabot_cli PRIVATE sabot_plot sabot sabot_kernel PkgConfig::JANSSON)
get_target_property(_app_inc sabot_cli INCLUDE_DIRECTORIES)
if(_app_inc MATCHES "${CMAKE_SOURCE_DIR}/src")
  message(FATAL_ERROR "sabot_cli must not see src/ (the program uses include/sabot/ only)")
endif()

# ---- install: headers, libraries, the program, a CMake package and pkg-config files ----
install(DIRECTORY include/sabot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/include/sabot/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sabot)
set(SABOT_INSTALL_LIBS sabot_kernel sabot sabot_plot)
if(SABOT_SHARED)
  list(APPEND SABOT_INSTALL_LIBS sabot_kernel_shared sabot_shared sabot_plot_shared)
endif()
install(TARGETS ${SABOT_INSTALL_LIBS} EXPORT sabotTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS sabot_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# sabot-mpirun: mpirun with Ctrl-C passed on to the ranks (Open MPI's mpirun cannot forward
# SIGINT), so an MPI campaign stops as a threaded one does, exit 130
if(SABOT_MPI AND MPI_C_FOUND)
  install(PROGRAMS scripts/sabot-mpirun DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT sabotTargets NAMESPACE sabot:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sabot)
include(CMakePackageConfigHelpers)
if(SABOT_MPI AND MPI_C_FOUND)
  set(SABOT_HAVE_MPI_CONFIG 1)
else()
  set(SABOT_HAVE_MPI_CONFIG 0)
endif()
configure_package_config_file(cmake/sabotConfig.cmake.in
  ${CMAKE_BINARY_DIR}/sabotConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sabot)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/sabotConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/sabotConfig.cmake ${CMAKE_BINARY_DIR}/sabotConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sabot)
# pkg-config files relative to their own folder (prefix = pcfiledir/..), so the installed tree
# can be moved (cmake --install --prefix DIR)
file(RELATIVE_PATH SABOT_PC_UP /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
# sabot.pc's users see what sabot::sabot's see: SABOT_HAVE_MPI (campaign.h's MPI run)
set(SABOT_PC_CFLAGS "")
if(SABOT_MPI AND MPI_C_FOUND)
  set(SABOT_PC_CFLAGS " -DSABOT_HAVE_MPI=1")
endif()
string(REGEX REPLACE "/$" "" SABOT_PC_UP "${SABOT_PC_UP}")
foreach(pc sabot-kernel sabot)
  configure_file(cmake/${pc}.pc.in ${CMAKE_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

# ---- tests: tests/test_*.c are cmocka programs, tests/cli_*.sh drive the CLI ----
# Labels: unit (tests/test_*.c), cli (tests/cli_*.sh), slow (over ~10 s in a Release build under
# ctest -j2 on 2 cores, measured: cli_fuzz 93 s, cli_kill 71 s, cli_bench 29 s, ...). The fast
# suite: ctest -L unit -LE slow.
set(SABOT_SLOW_TESTS test_continuity cli_badinput cli_bench cli_check cli_fuzz cli_journal cli_kill
    cli_mpi cli_mpi_kill cli_opt cli_outputs cli_plot cli_report cli_resource cli_robust cli_truth)
macro(sabot_test_labels name kind)
  if(${name} IN_LIST SABOT_SLOW_TESTS)
    set_tests_properties(${name} PROPERTIES LABELS "${kind};slow")
  else()
    set_tests_properties(${name} PROPERTIES LABELS "${kind}")
  endif()
endmacro()
enable_testing()
file(GLOB SABOT_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${SABOT_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/app)
  target_link_libraries(${name} PRIVATE sabot_plot sabot sabot_kernel PkgConfig::CMOCKA
                        PkgConfig::JANSSON PkgConfig::YAML NLopt::nlopt)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "SABOT_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  sabot_test_labels(${name} unit)
endforeach()
file(GLOB SABOT_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cli_*.sh)
# Under LeakSanitizer every command that draws a figure (plot, discard, uncertainty, and a
# campaign, which draws its studies') reports the process-wide caches of fontconfig, pango,
# cairo and glib, which they never free: those libraries only are suppressed for every CLI test
# (tests/testlib.sh's lsan_font_caches writes the same list), so a leak in sabot still fails.
set(SABOT_CLI_ENV "SABOT_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
if(SABOT_SANITIZE)
  set(supp "")
  foreach(lib libfontconfig.so libpango-1.0.so libpangocairo-1.0.so libpangoft2-1.0.so
              libcairo.so libglib-2.0.so libgobject-2.0.so libharfbuzz.so libfreetype.so)
    string(APPEND supp "leak:${lib}\n")
  endforeach()
  file(WRITE ${CMAKE_BINARY_DIR}/lsan-font-caches.supp "${supp}")
  list(APPEND SABOT_CLI_ENV
       "LSAN_OPTIONS=suppressions=${CMAKE_BINARY_DIR}/lsan-font-caches.supp:print_suppressions=0")
endif()
foreach(script ${SABOT_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:sabot_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SABOT_CLI_ENV}")
  sabot_test_labels(${name} cli)
endforeach()

# ---- the Python module (python/, docs/python.md): over the shared libraries ----
option(SABOT_PYTHON "Build, install and test the Python module sabot (needs SABOT_SHARED)" ON)
if(SABOT_PYTHON)
  add_subdirectory(python)
endif()
