include(GoogleTest)
# One test binary per module.
function(intent_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  # A test that skips itself (GTEST_SKIP: a feature the build lacks) shows as
  # skipped in ctest's summary, not as passed.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

add_subdirectory(common)
add_subdirectory(worlds)
add_subdirectory(irl)
add_subdirectory(mandril)
add_subdirectory(goals)
add_subdirectory(planning)
add_subdirectory(eval)
add_subdirectory(cli)
add_subdirectory(distributed)

# The layering (docs/design.md §1): every folder under intent/ one library, linking and including only those
# below it. The second test shows the check can fail: a planning header that includes a goals header.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layering.EveryLibraryIncludesOnlyItselfAndThoseBelowIt
         COMMAND ${Python3_EXECUTABLE} ${INTENT_ROOT}/tests/layering/check_layering.py ${INTENT_ROOT})
add_test(NAME Layering.AnIncludeFromPlanningIntoGoalsFailsTheCheck
         COMMAND ${Python3_EXECUTABLE} ${INTENT_ROOT}/tests/layering/check_layering.py ${INTENT_ROOT} --inject
                 planning:intent/goals/flo.hpp)
set_tests_properties(Layering.AnIncludeFromPlanningIntoGoalsFailsTheCheck PROPERTIES WILL_FAIL TRUE)

# README.md's quick starts, run exactly as the page shows them (tests/docs/quickstart_test.sh). The C++
# one installs the package and builds a project outside the tree against it with find_package; it is
# not in the sanitized build, where a consumer would need the sanitizer runtimes on its own link line.
add_test(NAME Docs.QuickStartCommandLine COMMAND ${INTENT_ROOT}/tests/docs/quickstart_test.sh cli ${CMAKE_BINARY_DIR}
                                                 ${INTENT_ROOT})
if(NOT INTENT_SANITIZE)
  add_test(NAME Docs.QuickStartCppFindsTheInstalledPackageAndInfersAReward
           COMMAND ${INTENT_ROOT}/tests/docs/quickstart_test.sh cpp ${CMAKE_BINARY_DIR} ${INTENT_ROOT})
endif()

# The Python package's suite (python/tests), against the modules in the build tree.
if(TARGET _intent)
  add_test(NAME Python.pytest
           COMMAND ${INTENT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${INTENT_ROOT}/python/tests)
  set_tests_properties(Python.pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;INTENT_SOURCE_DIR=${INTENT_ROOT};INTENT_BINARY=$<TARGET_FILE:intent>")
  add_test(NAME Docs.QuickStartPython COMMAND ${INTENT_ROOT}/tests/docs/quickstart_test.sh python ${CMAKE_BINARY_DIR}
                                              ${INTENT_ROOT})
endif()
