# An example consumer of the installed C++ client: what a lab's project writes.
cmake_minimum_required(VERSION 3.22)
project(frogger_client_consumer LANGUAGES CXX)
find_package(frogger_client 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE frogger::frogger_client)
