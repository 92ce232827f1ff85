# A plugin built outside the selfsim tree, against the installed package.
cmake_minimum_required(VERSION 3.25)
project(hello_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(selfsim REQUIRED)
selfsim_add_plugin(hello SOURCES hello.cpp)
