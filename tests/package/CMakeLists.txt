# A consumer project: proves an installed kintraj is found and usable.
cmake_minimum_required(VERSION 3.25)
project(kintraj_consumer LANGUAGES CXX)
find_package(kintraj REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kintraj::kintraj)
