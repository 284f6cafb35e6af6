# A separate project that uses an installed needleplan:
#   cmake -S examples/ompl_consumer -B consumer-build -DCMAKE_PREFIX_PATH=<needleplan prefix>
cmake_minimum_required(VERSION 3.16)
project(needleplan_ompl_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(needleplan 0.1 CONFIG REQUIRED)

add_executable(plan_example1 plan_example1.cpp)
target_link_libraries(plan_example1 PRIVATE needleplan::needleplan)
