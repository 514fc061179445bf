# A program that uses ugvr as a library: built against an installed ugvr (README.md), not as part of ugvr's
# own build. scripts/check-install.sh builds and runs it in CI.
cmake_minimum_required(VERSION 3.22)
project(ugvr_embed_example LANGUAGES CXX)

find_package(ugvr REQUIRED)  # ugvr::ugvr (libugvr.so) and ugvr::ugvr_static (libugvr.a); C++20 comes with them

add_executable(embed_example main.cpp)
target_link_libraries(embed_example PRIVATE ugvr::ugvr)
