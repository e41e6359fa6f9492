add_executable(size main.cc)
target_link_libraries(size PRIVATE bt_fleet bt_calibrate CLI11::CLI11 Threads::Threads)
target_include_directories(size PRIVATE ${CMAKE_SOURCE_DIR}/apps)
