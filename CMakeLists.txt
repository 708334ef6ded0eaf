cmake_minimum_required(VERSION 3.25)
project(msdm VERSION 0.1.0 LANGUAGES C CXX)

# msdm: Micro-Scale Dynamic Model wear toolkit. One project; every dependency is a Debian
# package found with find_package (scripts/debian-packages.txt lists them).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MSDM_WERROR "Treat warnings as errors" OFF)
# Off by default, so a build runs on any x86-64 machine; `make` (and so CI) turns it on, since
# there the tools are built and run on the same machine. Contraction is off, so the results do
# not depend on it (no fused multiply-adds); thread counts never change a bit.
option(MSDM_NATIVE "Compile for this machine's instruction set (-march=native)" OFF)
option(MSDM_WITH_FEM "Build the deal.II reference (fem_reference/)" ON)

# Floating-point contraction is switched off so that a result does not depend on whether the
# compiler fused a multiply-add; together with fixed summation orders this keeps runs
# bit-identical across thread counts and builds.
set(MSDM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MSDM_WERROR)
  list(APPEND MSDM_WARNINGS -Werror)
endif()
add_library(msdm_build_flags INTERFACE)
# -fno-math-errno: sqrt need not set errno, which lets loops with sqrt vectorize;
# -fno-trapping-math: no code here traps on floating-point exceptions, so GCC may compute both
# sides of a select (a division, a comparison) and if-convert, then vectorize, the bond loops.
# Neither changes a result: the same correctly rounded operations in the same order.
target_compile_options(msdm_build_flags INTERFACE ${MSDM_WARNINGS} -ffp-contract=off -fno-math-errno
                                                  -fno-trapping-math)
if(MSDM_NATIVE)
  target_compile_options(msdm_build_flags INTERFACE -march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GSL REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
set(MSDM_VTK_COMPONENTS CommonCore CommonDataModel CommonColor IOXML IOImage RenderingCore
    RenderingOpenGL2 RenderingAnnotation RenderingFreeType RenderingContext2D
    RenderingContextOpenGL2 ChartsCore ViewsContext2D InteractionStyle)
# Debian's VTK is built with MPI and refers to MPI::MPI_C.
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(VTK REQUIRED COMPONENTS ${MSDM_VTK_COMPONENTS})
find_package(X11 REQUIRED) # to ask whether a display opens before VTK renders (VTK aborts)
set(MSDM_VTK_TARGETS)
foreach(c ${MSDM_VTK_COMPONENTS})
  list(APPEND MSDM_VTK_TARGETS VTK::${c})
endforeach()
if(MSDM_WITH_FEM)
  find_package(deal.II 9.4 REQUIRED HINTS /usr/share/deal.II/cmake)
  # The imported targets are not loaded by find_package itself (deal.II's setup macro does it).
  if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
    include(${DEAL_II_TARGET_CONFIG})
  endif()
  message(STATUS "deal.II ${DEAL_II_VERSION} found (used by fem_reference/)")
endif()

enable_testing()
include(GoogleTest)

add_subdirectory(msdm)
add_subdirectory(reports)
add_subdirectory(runner)
add_subdirectory(bench)
if(MSDM_WITH_FEM)
  add_subdirectory(fem_reference)
  add_subdirectory(validation)
endif()

# cmake --install and the package configuration (find_package(msdm)).
include(cmake/msdmInstall.cmake)
