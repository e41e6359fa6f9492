file(GLOB BT_FLEET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
bt_library(fleet SOURCES ${BT_FLEET_SOURCES}
           DEPS bt_update bt_calibrate bt_twin bt_ingest bt_common nlohmann_json::nlohmann_json Threads::Threads)
# MPI is optional: without it, a run under mpirun stops with a ConfigError saying how to get it
# (docs/fleet.md). Only internal/mpi.cc sees <mpi.h>, through the C API (the deprecated C++
# bindings are skipped: they need libmpi_cxx).
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  set_source_files_properties(internal/mpi.cc PROPERTIES COMPILE_DEFINITIONS "BT_HAVE_MPI=1;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
  target_link_libraries(bt_fleet PRIVATE MPI::MPI_C)
  message(STATUS "bearingtwin: MPI found (${MPI_C_LIBRARIES}): fleet runs work under mpirun")
else()
  message(STATUS "bearingtwin: MPI not found: fleet runs under mpirun will refuse to start")
endif()
set(BT_HAVE_MPI ${MPI_C_FOUND} PARENT_SCOPE)
