# fem: deal.II finite-element conduction, -div(sigma grad phi) = f, on box domains.
# Few translation units on purpose: each deal.II-heavy one takes ~1 min and 1-2 GB to compile.
add_library(fem
  src/conduction/conduction_solver.cc
  src/conduction/layered_conductivity.cc
  src/conduction/sphere_contact_cell.cc
  src/conduction/voxel_conductivity.cc
)
target_include_directories(fem PUBLIC include)
deal_ii_setup_target(fem)
# deal_ii_setup_target adds the deal.II headers PRIVATE; our public headers include them, so
# dependents (coupling, apps, tests) need them too. Compile flags and the library propagate
# already (PUBLIC options, plain-signature link).
target_include_directories(fem SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
target_compile_options(fem PRIVATE -Wall -Wextra)
