# The limit reference kernel of `intent bench solver` (and of its test): -Ofast
# so that its exp/log loops vectorise (glibc's libmvec). Built in every
# configuration, since the CLI's bench verb uses it.
add_library(intent_limit_kernel STATIC limit_soft_bellman.cpp)
target_compile_options(intent_limit_kernel PRIVATE -Ofast)
target_link_libraries(intent_limit_kernel PUBLIC intent_worlds)

if(INTENT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(solver_bench solver_bench.cpp)
  target_link_libraries(solver_bench PRIVATE intent_irl benchmark::benchmark)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE intent_worlds benchmark::benchmark)
endif()
