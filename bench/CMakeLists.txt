# Benchmarks (not part of the library). dem_throughput: DEM particle-steps/s on a static packed bed,
# matched to the peer decks in bench/peers (see docs/benchmarks.md and bench/run_benchmarks.sh).
add_executable(dem_throughput dem_throughput.cc ${ANODE_SANITIZER_SOURCES})
target_link_libraries(dem_throughput PRIVATE dem)
target_compile_options(dem_throughput PRIVATE -Wall -Wextra)

# Conduction (issue 5): resistor network of ~1e6 contacts and FE with 2e6 unknowns on 1/2 MPI
# ranks, peak memory per unknown (bench/run_conduction_bench.sh).
add_executable(conduction_bench conduction_bench.cc)
target_link_libraries(conduction_bench PRIVATE coupling fem)

# Convergence sweep of the simple cubic array unit cell, FE vs Holm and the contact network
# (minutes; a study, not a test: results in docs/conduction.md section 6.4).
add_executable(sc_array_sweep sc_array_sweep.cc)
target_link_libraries(sc_array_sweep PRIVATE fem)
