add_executable(bench_fem bench_fem.cpp)
target_link_libraries(bench_fem PRIVATE cdem::fem benchmark::benchmark)
add_executable(bench_pcmm bench_pcmm.cpp)
target_link_libraries(bench_pcmm PRIVATE cdem::pcmm benchmark::benchmark)
