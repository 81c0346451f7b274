# Benchmarks (not part of the library). dem_throughput: DEM particle-steps/s on a static packed bed,
# matched to the peer decks in bench/peers (see docs/benchmarks.md and bench/run_benchmarks.sh).
add_executable(dem_throughput dem_throughput.cc ${ANODE_SANITIZER_SOURCES})
target_link_libraries(dem_throughput PRIVATE dem)
target_compile_options(dem_throughput PRIVATE -Wall -Wextra)

# Conduction (issue 5): resistor network of ~1e6 contacts and FE with 2e6 unknowns on 1/2 MPI
# ranks, peak memory per unknown (bench/run_conduction_bench.sh).
add_executable(conduction_bench conduction_bench.cc)
target_link_libraries(conduction_bench PRIVATE coupling fem)
