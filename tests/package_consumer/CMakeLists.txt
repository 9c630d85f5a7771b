# A tiny project outside the tree that uses an installed facade the way a user's PCL project would.
cmake_minimum_required(VERSION 3.20)
project(facade_consumer LANGUAGES CXX)
find_package(facade 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE facade::facade facade::pcd facade::evaluation)
