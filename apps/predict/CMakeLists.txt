add_executable(predict main.cc)
target_link_libraries(predict PRIVATE bt_prognosis CLI11::CLI11 Threads::Threads)
target_include_directories(predict PRIVATE ${CMAKE_SOURCE_DIR}/apps)
