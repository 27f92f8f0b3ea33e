# firmware_iface: the contract with the LDV's firmware (PROTOCOL.md), its codec (no libusb: the
# emulated LDV uses it too), the host driver over libusb, and the device's side as a C library
# (device/).
add_subdirectory(device)

pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)

add_library(ldvrig_firmware_codec src/frame_codec.cpp src/protocol.cpp)
target_include_directories(ldvrig_firmware_codec PUBLIC include)
target_link_libraries(ldvrig_firmware_codec PRIVATE PkgConfig::ISAL)
ldvrig_layer_check(ldvrig_firmware_codec)

add_library(ldvrig_firmware_host src/clock_sync.cpp src/ldv_device.cpp src/ldv_stream.cpp)
target_include_directories(ldvrig_firmware_host PUBLIC include)
target_link_libraries(ldvrig_firmware_host PUBLIC ldvrig_firmware_codec PkgConfig::LIBUSB Threads::Threads PRIVATE ldvrig_base)
ldvrig_layer_check(ldvrig_firmware_host)

# The udev rule that lets a non-root operator open the LDV (udev/README.md).
install(FILES udev/70-ldvrig-ldv.rules DESTINATION lib/udev/rules.d)

# The conformance suite of PROTOCOL.md (conformance/README.md).
add_subdirectory(conformance)
