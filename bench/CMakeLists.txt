# Google Benchmark programs; speed is measured here, never asserted in tests.
# bench/run-benchmarks runs them with the whole validation and the scipy peer.
find_package(benchmark REQUIRED)
add_executable(bench_coscad bench_coscad.cc)
target_link_libraries(bench_coscad PRIVATE coscad_engine benchmark::benchmark)

# coscad's RK45 (and DOP853) against Boost.Odeint and SUNDIALS ARKODE on the
# same right-hand side, at matched achieved error (bench/peer_compiled.cc).
find_package(Boost 1.74 REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS arkode nvecserial)
add_executable(peer_compiled peer_compiled.cc)
target_link_libraries(peer_compiled PRIVATE coscad_engine Boost::headers SUNDIALS::arkode SUNDIALS::nvecserial)
