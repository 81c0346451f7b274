# One GoogleTest executable per module. Tiers are labelled by the test suite's name prefix:
#   Unit*         -> label unit          (fast, pure functions)
#   Verification* -> label verification  (analytic solutions, conservation, convergence)
#   Validation*   -> label validation    (against measured data)
# so `ctest -L unit` is the quick loop and `ctest -L verification` checks the physics.
find_package(GTest REQUIRED)
include(GoogleTest)

# RUNS_ANODE: the tests run the `anode` binary (its path in ANODE_BINARY). Only such an executable
# names the binary: a $<TARGET_FILE:anode> in the discovery step makes the test target depend on
# the whole `anode` build.
function(anode_test_executable name)
  cmake_parse_arguments(T "RUNS_ANODE" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${ANODE_SANITIZER_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBRARIES} GTest::gtest GTest::gtest_main)
  set(environment "")
  if(T_RUNS_ANODE)
    set(environment ENVIRONMENT "ANODE_BINARY=$<TARGET_FILE:anode>")
    add_dependencies(${name} anode)
  endif()
  foreach(tier IN ITEMS Unit Verification Validation)
    string(TOLOWER ${tier} label)
    gtest_discover_tests(${name}
      TEST_FILTER "${tier}*"
      TEST_PREFIX "${name}."
      PROPERTIES LABELS "${label}" ${environment}
      DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

anode_test_executable(dem_tests
  SOURCES
    dem/test_clump_mass.cc
    dem/test_contact_laws.cc
    dem/test_io.cc
    dem/test_walls.cc
    dem/test_neighbors.cc
    dem/test_collisions.cc
    dem/test_dynamics.cc
    dem/test_restart.cc
    dem/test_bed_analysis.cc
    dem/test_grain_feed.cc
    dem/test_recipe.cc
    dem/test_burgers_contact.cc
    dem/test_dsr.cc
    dem/test_paste.cc
  LIBRARIES dem models)  # models: closed-form Burger's responses (test side only; dem has no Ceres)
target_include_directories(dem_tests PRIVATE ${HDF5_INCLUDE_DIRS})
# The thesis reference tables (recipes, size fractions): the copy shipped in data/reference.
set(ANODE_REFERENCE_DIR "${CMAKE_SOURCE_DIR}/data/reference" CACHE PATH
    "Directory of the reference CSV tables (the copy shipped in data/reference)")
target_compile_definitions(dem_tests PRIVATE ANODE_REFERENCE_DIR="${ANODE_REFERENCE_DIR}")

find_package(VTK COMPONENTS IOXML CommonCore CommonDataModel QUIET)
if(NOT VTK_FOUND)
  message(FATAL_ERROR "the tests read VTK files back with VTK: install 'libvtk9-dev' (run: bash scripts/install-deps.sh)")
endif()
anode_test_executable(apps_tests RUNS_ANODE
  SOURCES
    apps/test_command_line.cc
    apps/test_lab_scenes.cc
    apps/test_shapes_cli.cc
    apps/test_fit_burgers.cc
    apps/test_loop_cli.cc
    apps/test_voids_cli.cc
    apps/test_study_cli.cc
    apps/test_vbd_predict_cli.cc
  LIBRARIES dem models anode_cli VTK::IOXML VTK::CommonCore VTK::CommonDataModel)
target_compile_definitions(apps_tests PRIVATE ANODE_REFERENCE_DIR="${ANODE_REFERENCE_DIR}"
                           ANODE_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples")
# test_study_cli: the HDF5 C API, to make a state.h5 as written before the study stored its cell.
target_include_directories(apps_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(apps_tests PRIVATE ${HDF5_C_LIBRARIES})

# FE conduction (deal.II; the headers come through fem's PUBLIC include directories) and the
# resistor-network / constriction side of the coupling.
anode_test_executable(fem_tests SOURCES fem/test_conduction.cc LIBRARIES fem)
anode_test_executable(coupling_tests SOURCES coupling/test_network.cc coupling/test_contact_network.cc coupling/test_fields.cc LIBRARIES coupling)

# Analytic material models and their fits (Burger's model, Ceres).
anode_test_executable(models_tests SOURCES models/test_burgers.cc models/test_burgers_temperature.cc models/test_sweep_csv.cc models/test_loop.cc models/test_compressible_packing.cc models/test_vbd_prediction.cc models/test_suspension.cc models/test_fines_coarse_graining.cc LIBRARIES models coupling_network)
target_compile_definitions(models_tests PRIVATE ANODE_REFERENCE_DIR="${ANODE_REFERENCE_DIR}")

# dem_geometry: meshes, grain shapes, STL -> clump fitting (CGAL, Assimp).
anode_test_executable(geometry_tests SOURCES geometry/test_geometry.cc geometry/test_void_tracking.cc LIBRARIES dem_geometry)
