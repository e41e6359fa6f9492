add_executable(simulate main.cc)
target_link_libraries(simulate PRIVATE bt_twin CLI11::CLI11)
target_include_directories(simulate PRIVATE ${CMAKE_SOURCE_DIR}/apps)
