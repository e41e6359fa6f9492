# `cmake --install build --prefix P`: the libraries, their public headers (never internal/), the
# CLIs, a CMake package (find_package(bearingtwin CONFIG REQUIRED), targets bearingtwin::<module>)
# and a pkg-config file (docs/install.md). Included from the top-level CMakeLists.txt after the
# modules and apps are defined.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(_bt_libraries GLOBAL PROPERTY BT_LIBRARIES)
install(TARGETS ${_bt_libraries} EXPORT bearingtwinTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bearingtwin)
foreach(module ${BT_MODULES})
  # Headers keep their module folder ("signal/envelope.h"), under include/bearingtwin so that
  # the short module names do not clash with other packages' folders.
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/src/${module}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bearingtwin/${module}
          FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
endforeach()

set(_bt_apps "")
foreach(dir ${_app_dirs})
  get_filename_component(_name ${dir} NAME)
  if(TARGET ${_name})
    list(APPEND _bt_apps ${_name})
  endif()
endforeach()
install(TARGETS ${_bt_apps} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(_bt_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/bearingtwin)
if(BT_HAVE_MPI)
  set(BT_HAVE_MPI_VALUE TRUE)
else()
  set(BT_HAVE_MPI_VALUE FALSE)
endif()
install(EXPORT bearingtwinTargets NAMESPACE bearingtwin:: DESTINATION ${_bt_cmake_dir})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/bearingtwinConfig.cmake.in
    ${CMAKE_BINARY_DIR}/bearingtwinConfig.cmake INSTALL_DESTINATION ${_bt_cmake_dir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/bearingtwinConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/bearingtwinConfig.cmake
              ${CMAKE_BINARY_DIR}/bearingtwinConfigVersion.cmake
        DESTINATION ${_bt_cmake_dir})

# pkg-config: one package, every library (static, so the dependencies go in Requires.private
# and Libs.private; use `pkg-config --static --libs bearingtwin`).
set(BT_PC_LIBS "")
foreach(module ${BT_MODULES_LINK_ORDER})
  string(APPEND BT_PC_LIBS " -lbearingtwin_${module}")
endforeach()
file(RELATIVE_PATH BT_PC_UP /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
configure_file(${CMAKE_SOURCE_DIR}/cmake/bearingtwin.pc.in ${CMAKE_BINARY_DIR}/bearingtwin.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/bearingtwin.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
