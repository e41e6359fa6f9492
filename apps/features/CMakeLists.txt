add_executable(features main.cc)
target_link_libraries(features PRIVATE bt_signal CLI11::CLI11)
target_include_directories(features PRIVATE ${CMAKE_SOURCE_DIR}/apps)
