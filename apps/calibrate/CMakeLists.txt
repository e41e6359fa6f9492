add_executable(calibrate main.cc)
target_link_libraries(calibrate PRIVATE bt_fleet bt_calibrate bt_update CLI11::CLI11 Threads::Threads)
target_include_directories(calibrate PRIVATE ${CMAKE_SOURCE_DIR}/apps)
