cmake_minimum_required(VERSION 3.22)
# Builds go to build/<preset> (cmake --preset release): an in-source build
# would scatter CMake's files over the tree that git tracks.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "intent refuses in-source builds: use `cmake --preset release` (build/release) or "
                      "`cmake -S . -B build/NAME`, then remove CMakeCache.txt and CMakeFiles/ from the source tree.")
endif()
project(intent VERSION 0.1.0 DESCRIPTION "Infer what a person wants from little evidence, and plan with it" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python extension modules (python/).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The instruction set (-march=VALUE): native tunes for the build machine's CPU (the fastest here; the
# result runs on CPUs like it only); a level such as x86-64-v2 (any x86-64 CPU since ~2009) or x86-64-v3
# (AVX2 + FMA) builds for every CPU that has it; empty, the compiler's baseline. An installed intent
# passes it on to the projects that link it (intent/common/CMakeLists.txt).
set(INTENT_MARCH "native" CACHE STRING "Instruction set, -march=VALUE: native, x86-64-v2, x86-64-v3, ... or empty")
option(INTENT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(INTENT_BUILD_BENCH "Build the benchmark programs" ON)
option(INTENT_SANITIZE "Instrument everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INTENT_FUZZ "Build only the libFuzzer targets of the readers (clang; no LibTorch, FCL, OMPL or Ipopt)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra)
# Only the shared libraries a binary uses are its own dependencies. This also
# decides which MPI_Comm_rank intent calls: MUMPS' sequential build (under
# Ipopt) exports stub MPI_Init / MPI_Comm_rank / MPI_Finalize, and a binary
# that lists libdmumps_seq before libmpi binds those to the stubs (every rank
# then believed it was rank 0: the defect the sanitized build showed). With
# --as-needed, MUMPS comes in only behind libipopt, after libmpi.
add_link_options(LINKER:--as-needed)
if(INTENT_SANITIZE OR INTENT_FUZZ)
  # Every undefined behaviour is an error that stops the run, not a warning.
  set(INTENT_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${INTENT_SANITIZER_FLAGS})
  add_link_options(${INTENT_SANITIZER_FLAGS})
  # Instrumented code runs several times slower: the planners' calibrated
  # rates and the tests' time budgets take it into account.
  add_compile_definitions(INTENT_SANITIZED_BUILD=1)
endif()
if(INTENT_MARCH)
  add_compile_options(-march=${INTENT_MARCH})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false 'maybe-uninitialized' and 'array-bounds' positives
    # inside its own AVX-512 intrinsics whenever Eigen's packet math is inlined.
    add_compile_options(-Wno-maybe-uninitialized -Wno-array-bounds)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)  # imgcodecs: image input, intent/goals/ only
find_package(PNG REQUIRED)  # PNG output (intent/worlds/png.cpp)

# The libraries live under intent/, one folder each, headers next to their sources, and are included by
# the path an installed package has too: #include "intent/irl/soft_bellman.hpp".
set(INTENT_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
configure_file(intent/common/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/intent/common/version.hpp @ONLY)

# Distributed meta-training (mpirun / srun); the binary also runs without a launcher.
if(INTENT_FUZZ)
  set(INTENT_WITH_MPI OFF)
else()
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API from C++; not the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX QUIET)
  option(INTENT_WITH_MPI "Distributed meta-training over MPI (ON when MPI is found)" ${MPI_CXX_FOUND})
  if(INTENT_WITH_MPI AND NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "INTENT_WITH_MPI is ON but no MPI was found (Debian: libopenmpi-dev openmpi-bin)")
  endif()
  message(STATUS "intent: distributed meta-training over MPI: ${INTENT_WITH_MPI}")
endif()

if(INTENT_FUZZ)
  # The readers alone, with coverage instrumentation for libFuzzer.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "INTENT_FUZZ needs clang for libFuzzer: configure with the fuzz preset (clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_subdirectory(intent/common)
  add_subdirectory(intent/worlds)
  add_subdirectory(fuzz)
  return()
endif()

find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
find_package(Torch REQUIRED)

# The libraries, one folder and one target each, from the bottom of the house up (docs/design.md §1): a
# library links only those above it in this list (tests/layering checks the includes say the same).
add_subdirectory(intent/common)        # intent_common: errors, JSON, files, RNG, statistics
add_subdirectory(intent/common/torch)  # intent_torch_common: LibTorch model files and training loops
add_subdirectory(intent/worlds)        # intent_worlds: MDPs, worlds, tasks, formats, pictures
add_subdirectory(intent/irl)           # intent_irl: the soft-Bellman solver, MaxEnt IRL
add_subdirectory(intent/irl/mandril)   # intent_mandril: meta-learned reward priors (LibTorch)
add_subdirectory(intent/planning)      # intent_planning: cost fields, collision, OMPL, Ipopt, goal search
add_subdirectory(intent/goals)         # intent_goals: goal classifiers (LibTorch)
add_subdirectory(intent/eval)          # intent_eval: the evaluation protocols over all of the above
add_subdirectory(bench)
add_subdirectory(cli)
add_subdirectory(python)
include(cmake/install.cmake)

if(INTENT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
