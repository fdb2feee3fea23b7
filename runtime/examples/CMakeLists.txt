# The embedding examples, built against an installed penmime:
#   cmake -S runtime/examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.20)
project(penmime_examples C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(penmime REQUIRED)
add_executable(replay_cpp replay.cpp)
target_link_libraries(replay_cpp PRIVATE penmime::runtime)
add_executable(replay_c replay.c)
target_link_libraries(replay_c PRIVATE penmime::runtime)
