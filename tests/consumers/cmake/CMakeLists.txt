# SPDX-License-Identifier: MIT
# A CMake project consuming an installed cornercal through pkg-config
# (scripts/check-consumers.sh sets PKG_CONFIG_PATH to the install prefix).
cmake_minimum_required(VERSION 3.13)
project(consumer C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CORNERCAL REQUIRED IMPORTED_TARGET cornercal)
add_executable(hello hello.c)
set_property(TARGET hello PROPERTY C_STANDARD 99)
target_link_libraries(hello PkgConfig::CORNERCAL)
