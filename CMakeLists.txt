# anode-dem: coupled DEM + FEM simulation of coke/pitch anode materials.
cmake_minimum_required(VERSION 3.22)
project(anode_dem VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release or Debug (the two deal.II supports)" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(ANODE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ANODE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ANODE_NATIVE "Tune for the build machine (-march=native)" OFF)
option(ANODE_BUILD_BENCH "Build the benchmarks in bench/" ON)

set(ANODE_SANITIZER_SOURCES "")  # added to every executable
if(ANODE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
  set(ANODE_SANITIZER_SOURCES ${CMAKE_SOURCE_DIR}/cmake/sanitizer_options.cc)
endif()
if(ANODE_NATIVE)
  add_compile_options(-march=native)
endif()

# Each dependency names the Debian package that provides it (scripts/install-deps.sh).
macro(anode_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "anode-dem needs ${pkg}: install the Debian package '${debian}' "
                        "(run: bash scripts/install-deps.sh)")
  endif()
endmacro()

anode_require(Eigen3 libeigen3-dev 3.4 NO_MODULE)
anode_require(OpenMP "libgomp1 (part of build-essential)")
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 COMPONENTS C QUIET)
if(NOT HDF5_FOUND)
  message(FATAL_ERROR "anode-dem needs HDF5: install the Debian package 'libhdf5-dev' (run: bash scripts/install-deps.sh)")
endif()
anode_require(deal.II libdeal.ii-dev 9.4 HINTS /usr/share/cmake/deal.II)
if(NOT DEAL_II_WITH_TRILINOS OR NOT DEAL_II_WITH_P4EST OR NOT DEAL_II_WITH_MPI)
  message(FATAL_ERROR "deal.II must be built with Trilinos, p4est and MPI (Debian's libdeal.ii-dev is)")
endif()

# Project version and git revision, recorded in every run.json and checkpoint. The header is
# regenerated on every build (cmake/git_revision.cmake), so an incremental build does not keep
# the revision of the last configure; dem and anode_cli, whose sources include it, depend on it.
set(ANODE_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/dem/core/version.h)
set(_anode_version_args -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DINPUT=${CMAKE_SOURCE_DIR}/dem/include/dem/core/version.h.in -DOUTPUT=${ANODE_VERSION_HEADER}
    -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake)
add_custom_target(anode_version_header
                  COMMAND ${CMAKE_COMMAND} ${_anode_version_args}
                  BYPRODUCTS ${ANODE_VERSION_HEADER}
                  COMMENT "version header (git revision)")

add_subdirectory(dem)
add_subdirectory(models)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(apps)
if(ANODE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(ANODE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
