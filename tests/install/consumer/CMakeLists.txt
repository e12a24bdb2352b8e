# A project outside semiactive that uses its installed package: it links the real-time core only (the
# LPV MPC law of semiactive::control) and runs one control step.
cmake_minimum_required(VERSION 3.25)
project(semiactive_consumer LANGUAGES CXX)

find_package(semiactive 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE semiactive::control)
