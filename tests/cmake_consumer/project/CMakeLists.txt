# A user's own project: find the installed multiarm and link it.
cmake_minimum_required(VERSION 3.16)
project(multiarm_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(multiarm REQUIRED)
add_executable(plan_example plan_example.cpp)
target_link_libraries(plan_example PRIVATE multiarm::multiarm)
