add_executable(generate main.cc)
target_link_libraries(generate PRIVATE bt_fleet bt_calibrate CLI11::CLI11 Threads::Threads)
target_include_directories(generate PRIVATE ${CMAKE_SOURCE_DIR}/apps)
