# models: analytic and semi-empirical material models and their fits to measured data
# (Burger's viscoelastic model and its Ceres fit). Eigen + Ceres; no deal.II. Uses dem only for
# the shared error types (dem::InputError, exit code 2 in the apps).
find_package(Ceres QUIET)
if(NOT Ceres_FOUND)
  message(FATAL_ERROR "anode-dem needs Ceres: install the Debian package 'libceres-dev' (run: bash scripts/install-deps.sh)")
endif()
add_library(models
  src/burgers.cc
  src/burgers_fit.cc
  src/sweep_csv.cc
)
target_include_directories(models PUBLIC include)
target_link_libraries(models PUBLIC dem Eigen3::Eigen PRIVATE Ceres::ceres)
target_compile_options(models PRIVATE -Wall -Wextra)
