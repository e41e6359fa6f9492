add_executable(freqs main.cc)
target_link_libraries(freqs PRIVATE bt_signal CLI11::CLI11)
target_include_directories(freqs PRIVATE ${CMAKE_SOURCE_DIR}/apps)
