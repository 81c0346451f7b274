# Benchmarks (not part of the library). dem_throughput: DEM particle-steps/s on a static packed bed,
# matched to the peer decks in bench/peers (see docs/benchmarks.md and bench/run_benchmarks.sh).
add_executable(dem_throughput dem_throughput.cc ${ANODE_SANITIZER_SOURCES})
target_link_libraries(dem_throughput PRIVATE dem)
target_compile_options(dem_throughput PRIVATE -Wall -Wextra)
