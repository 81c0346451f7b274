# The `anode` executable: thin drivers, one folder per subcommand (style G13).
add_library(anode_app_common STATIC
  common/parameters.cc
  common/scene_parameters.cc
  common/grain_sample.cc
  common/mixture_parameters.cc
)
target_include_directories(anode_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Default reference tables: the copy of the thesis data shipped in data/reference.
target_compile_definitions(anode_app_common PUBLIC ANODE_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/data/reference")
target_link_libraries(anode_app_common dem)  # plain signature (deal_ii_setup_target)
deal_ii_setup_target(anode_app_common)

# The command line and all subcommands: a library, so that tests/apps can also run it in-process.
add_library(anode_cli STATIC
  command_line.cc
  commands.cc
  pour/pour.cc
  conduct/conduct.cc
  vbd/vbd.cc
  vbd_predict/vbd_predict.cc
  tilt/tilt.cc
  repose/repose.cc
  fit_burgers/fit_burgers.cc
  dsr/dsr.cc
  loop/loop.cc
  study/study.cc
  shapes/shapes.cc
  voids/voids.cc
  compact/compact.cc
  penetrate/penetrate.cc
  calibrate/calibrate.cc
  calibrate/inversion.cc
)
target_link_libraries(anode_cli anode_app_common dem dem_geometry models fem coupling)
deal_ii_setup_target(anode_cli)
add_dependencies(anode_cli anode_version_header)  # command_line.cc prints the revision

add_executable(anode main.cc ${ANODE_SANITIZER_SOURCES})
target_link_libraries(anode anode_cli)
deal_ii_setup_target(anode)
