find_package(benchmark REQUIRED)
add_executable(solver_bench solver_bench.cpp)
target_link_libraries(solver_bench PRIVATE intent_irl benchmark::benchmark)
