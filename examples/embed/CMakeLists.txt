# A program outside vitrum's tree that uses the installed package.
cmake_minimum_required(VERSION 3.25)
project(vitrum_embed LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(vitrum 0.1 REQUIRED)
add_executable(vitrum_embed main.cpp)
target_link_libraries(vitrum_embed PRIVATE vitrum::vitrum)
