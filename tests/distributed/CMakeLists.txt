# Runs intent under mpirun; skips itself when intent was built without MPI.
intent_test(distributed_tests distributed_test.cpp)
target_link_libraries(distributed_tests PRIVATE intent_torch_common)
target_compile_definitions(distributed_tests PRIVATE INTENT_BINARY="$<TARGET_FILE:intent>"
                           INTENT_WITH_MPI=$<BOOL:${INTENT_WITH_MPI}>)
add_dependencies(distributed_tests intent)
