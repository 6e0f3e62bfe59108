add_library(intent_common
  error.cpp
  instruction_set.cpp
  json_reader.cpp
  atomic_file.cpp
  progress.cpp
  rng.cpp
  statistics.cpp
  option_checks.cpp
  test_steps.cpp
  meta_learning.cpp
  model_metadata.cpp
  distributed.cpp)
# "intent/common/error.hpp": the repository root (and the generated version.hpp) here, the installed
# include/ there.
target_include_directories(intent_common PUBLIC $<BUILD_INTERFACE:${INTENT_ROOT}>
                                                $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
                                                $<INSTALL_INTERFACE:include>)
target_link_libraries(intent_common PUBLIC nlohmann_json::nlohmann_json)
if(INTENT_WITH_MPI)
  # Only distributed.cpp includes <mpi.h>.
  target_link_libraries(intent_common PRIVATE MPI::MPI_CXX)
  set_source_files_properties(distributed.cpp PROPERTIES COMPILE_DEFINITIONS INTENT_WITH_MPI)
endif()
target_compile_features(intent_common PUBLIC cxx_std_17)
if(INTENT_MARCH)
  # Eigen's fixed-size types align and vectorise by the instruction set, so
  # code that shares them with the installed libraries must be built for the
  # same one (the build tree sets it for everything already).
  target_compile_options(intent_common INTERFACE $<INSTALL_INTERFACE:-march=${INTENT_MARCH}>)
endif()
