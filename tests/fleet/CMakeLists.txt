bt_test(fleet_test SOURCES fleet_test.cc DEPS bt_fleet LABEL fleet)
bt_test(fleet_cli_test SOURCES fleet_cli_test.cc DEPS bt_fleet LABEL fleet)
add_dependencies(fleet_cli_test calibrate generate)
# mpirun and ASan do not mix (Open MPI's allocations are reported as leaks at exit), so the MPI
# test runs in the Release stage only (docs/fleet.md).
find_program(BT_MPIRUN mpirun)
if(BT_HAVE_MPI AND BT_MPIRUN)
  bt_test(fleet_mpi_test SOURCES fleet_mpi_test.cc DEPS bt_fleet LABEL slow_sanitize)
  target_compile_definitions(fleet_mpi_test PRIVATE BT_MPIRUN="${BT_MPIRUN}")
  add_dependencies(fleet_mpi_test calibrate generate)
endif()
# size --manifest and update --manifest on real CWRU records (skipped without them).
bt_test(fleet_record_manifest_test SOURCES record_manifest_test.cc DEPS bt_fleet LABEL fleet)
add_dependencies(fleet_record_manifest_test size update)
