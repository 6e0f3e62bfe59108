# A project outside intent's tree that uses an installed intent the way a
# user's would: find_package, then link a namespaced target.
cmake_minimum_required(VERSION 3.22)
project(intent_consumer LANGUAGES CXX)
find_package(intent 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE intent::irl)
