# registers: register maps and their codec, the contract of the bench's Modbus devices, shared with
# the simulated devices of fixtures/ (as firmware_iface's frame codec is shared with the emulated LDV).
add_library(ldvrig_registers src/register_codec.cpp src/register_map.cpp)
target_include_directories(ldvrig_registers PUBLIC include)
target_link_libraries(ldvrig_registers PUBLIC ldvrig_rig_files)
ldvrig_layer_check(ldvrig_registers)
