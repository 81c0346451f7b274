# dem: the discrete element core. Depends on Eigen, HDF5 and OpenMP only (no deal.II here).
add_library(dem
  src/analysis/bed.cc
  src/analysis/heap_profile.cc
  src/contact/contact_law.cc
  src/contact/linear_contact_block.cc
  src/integrate/rigid_rotation.cc
  src/integrate/simulation.cc
  src/io/atomic_file.cc
  src/io/checkpoint.cc
  src/io/csv_reader.cc
  src/io/csv_writer.cc
  src/io/hdf5_file.cc
  src/io/json_writer.cc
  src/io/particle_output.cc
  src/io/progress.cc
  src/io/run_directory.cc
  src/io/vtk_reader.cc
  src/io/vtk_writer.cc
  src/neighbors/neighbor_list.cc
  src/particles/clump_library.cc
  src/particles/clump_shapes.cc
  src/particles/clump_template.cc
  src/particles/insertion.cc
  src/particles/material.cc
  src/particles/particle_system.cc
  src/particles/recipe.cc
  src/scenes/container.cc
  src/scenes/dsr.cc
  src/scenes/paste.cc
  src/scenes/pitch_compaction.cc
  src/scenes/grain_feed.cc
  src/walls/servo.cc
  src/walls/wall.cc
)
target_include_directories(dem PUBLIC include ${CMAKE_BINARY_DIR}/generated)
add_dependencies(dem anode_version_header)  # run_directory.cc and checkpoint.cc record the revision
target_include_directories(dem SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE ${HDF5_C_LIBRARIES})
target_compile_options(dem PRIVATE -Wall -Wextra)

# dem_geometry: surface meshes (Assimp I/O), the grain shape generator, STL -> sphere-clump
# fitting and the clump library loader (CGAL for hulls, inside tests and distance queries).
# A separate target so that the core `dem` stays Eigen/HDF5/OpenMP only.
anode_require(assimp libassimp-dev)
anode_require(CGAL libcgal-dev)
add_library(dem_geometry
  src/geometry/clump_fit.cc
  src/geometry/grain_shapes.cc
  src/geometry/mesh_io.cc
  src/geometry/triangle_mesh.cc
  src/geometry/void_tracking.cc
)
target_include_directories(dem_geometry PUBLIC include)
target_link_libraries(dem_geometry PUBLIC dem PRIVATE assimp::assimp CGAL::CGAL)
target_compile_options(dem_geometry PRIVATE -Wall -Wextra)
