# A program outside the bearingtwin tree that uses the installed package (docs/install.md):
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(bearingtwin_consumer LANGUAGES CXX)
find_package(bearingtwin CONFIG REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE bearingtwin::signal bearingtwin::twin)
