include(GoogleTest)
# One test binary per module.
function(intent_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(worlds)
add_subdirectory(irl)
add_subdirectory(mandril)
add_subdirectory(goals)
add_subdirectory(planning)
add_subdirectory(cli)
