# examples/: small programs built against the INSTALLED sabot (find_package(sabot)), each a
# worked use of the public interface that CI builds and runs (scripts/test.sh).
cmake_minimum_required(VERSION 3.18)
project(sabot_examples LANGUAGES C)
set(CMAKE_C_STANDARD 11)
# SABOT_EXAMPLES_SHARED: link the shared libraries (sabot::sabot_kernel_shared) instead of the
# static ones; scripts/test.sh builds both.
option(SABOT_EXAMPLES_SHARED "Link the installed shared libraries" OFF)
find_package(sabot 0.1 REQUIRED CONFIG)
add_executable(run_design run_design.c)
target_compile_options(run_design PRIVATE -Wall -Wextra -Werror)
if(SABOT_EXAMPLES_SHARED)
  target_link_libraries(run_design PRIVATE sabot::sabot_kernel_shared)
else()
  target_link_libraries(run_design PRIVATE sabot::sabot_kernel)
endif()
