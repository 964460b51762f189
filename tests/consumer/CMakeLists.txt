# SPDX-License-Identifier: MIT
# A project outside the tree that uses the installed package, as a user's would: the test
# "package.consumer" (tests/CMakeLists.txt) installs the build into a temporary prefix, then
# configures, builds and runs this against it. It fails when the package config misses a
# dependency the static library needs, or a header is not installed.
cmake_minimum_required(VERSION 3.25)
project(vibroimpact_consumer LANGUAGES CXX)

find_package(vibroimpact REQUIRED)

add_executable(vibroimpact_consumer main.cpp)
target_link_libraries(vibroimpact_consumer PRIVATE vibroimpact::vibroimpact)
