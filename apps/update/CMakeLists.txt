add_executable(update main.cc)
target_link_libraries(update PRIVATE bt_fleet bt_update CLI11::CLI11)
target_include_directories(update PRIVATE ${CMAKE_SOURCE_DIR}/apps)
