# base: the tiny layer below firmware_iface, rig and fixtures (the host's monotonic clock).
add_library(ldvrig_base INTERFACE)
target_include_directories(ldvrig_base INTERFACE include)
