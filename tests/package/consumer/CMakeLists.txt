# A downstream project of the installed asvnav (scripts/test-package): find_package gives the
# targets and their dependencies.
cmake_minimum_required(VERSION 3.25)
project(asvnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(asvnav 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE asvnav::filter asvnav::protocol)
