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

add_compile_options(-Wall -Wextra)
if(SABOT_WERROR)
  add_compile_options(-Werror)
endif()
if(SABOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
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
# PLplot through pkg-config: its CMake config is broken on Debian 12.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

# ---- the library: every src/*.c except the CLI entry point ----
file(GLOB SABOT_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)
list(REMOVE_ITEM SABOT_LIB_SOURCES ${CMAKE_SOURCE_DIR}/src/main.c)
add_library(sabotlib STATIC ${SABOT_LIB_SOURCES})
set_target_properties(sabotlib PROPERTIES OUTPUT_NAME sabot)
target_include_directories(sabotlib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(sabotlib PUBLIC
  NLopt::nlopt SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense
  PkgConfig::YAML PkgConfig::JANSSON PkgConfig::PLPLOT Threads::Threads m)

add_executable(sabot ${CMAKE_SOURCE_DIR}/src/main.c)
target_link_libraries(sabot PRIVATE sabotlib)

# ---- tests: tests/test_*.c are cmocka programs, tests/cli_*.sh drive the CLI ----
enable_testing()
file(GLOB SABOT_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${SABOT_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sabotlib PkgConfig::CMOCKA)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "SABOT_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
file(GLOB SABOT_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cli_*.sh)
foreach(script ${SABOT_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:sabot> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "SABOT_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
