add_library(intent_common
  error.cpp
  json_reader.cpp
  atomic_file.cpp
  progress.cpp
  rng.cpp
  statistics.cpp
  option_checks.cpp
  model_metadata.cpp
  distributed.cpp)
target_include_directories(intent_common PUBLIC ${INTENT_ROOT} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(intent_common PUBLIC nlohmann_json::nlohmann_json)
if(INTENT_WITH_MPI)
  # Only distributed.cpp includes <mpi.h>.
  target_link_libraries(intent_common PRIVATE MPI::MPI_CXX)
  set_source_files_properties(distributed.cpp PROPERTIES COMPILE_DEFINITIONS INTENT_WITH_MPI)
endif()
if(NOT INTENT_FUZZ)
  add_subdirectory(torch)
endif()
