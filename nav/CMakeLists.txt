# nav: the mathematics of ldvrig. A folder per concern, a library per folder; the arrows point one
# way (each folder's README says what it may use, and cmake/layers.cmake makes the build refuse
# anything else). Eigen and the standard library only; no device, no file format beyond the drives' and the recorders' logs that importers/ reads.
#
#   earth  <-  drive_files  <-  inertial  <-  velocity_aided
#     ^                                            |
#     +--------  velocity_sensors  <---------------+
#                    ^
#                    +--  bench_fit
#
#   importers -> earth, drive_files (recorders' logs into a drive's records)
#   simulator -> earth, drive_files, inertial, velocity_sensors (a test instrument: nothing above
#   uses it, and the navigation never does)
#
# The navigation knows no simulator; the bench fit knows no drive file; the drive files know no filter.
add_subdirectory(earth)
add_subdirectory(drive_files)
add_subdirectory(importers)
add_subdirectory(inertial)
add_subdirectory(velocity_sensors)
add_subdirectory(velocity_aided)
add_subdirectory(bench_fit)
add_subdirectory(simulator)
