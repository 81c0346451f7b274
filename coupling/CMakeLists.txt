# coupling: DEM results -> conduction (contact resistor network, constriction laws). Depends on
# dem and fem.
add_library(coupling
  src/constriction.cc
  src/contact_network.cc
  src/fields.cc
  src/resistor_network.cc
)
target_include_directories(coupling PUBLIC include)
target_link_libraries(coupling dem fem)  # plain signature: deal_ii_setup_target uses it
deal_ii_setup_target(coupling)
target_compile_options(coupling PRIVATE -Wall -Wextra)
