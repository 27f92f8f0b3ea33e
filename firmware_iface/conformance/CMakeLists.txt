# The conformance suite of PROTOCOL.md (`ldvrig ldv conformance`): any LDV held to the page rule
# by rule from the host's side, over libusb. It may use the host driver and the page's codec.
add_library(ldvrig_ldv_conformance src/conformance.cpp src/frame_scan.cpp src/rules.cpp src/usb_probe.cpp)
target_include_directories(ldvrig_ldv_conformance PUBLIC include)
target_link_libraries(ldvrig_ldv_conformance PUBLIC ldvrig_firmware_host PRIVATE ldvrig_ldv_device ldvrig_base PkgConfig::LIBUSB)
ldvrig_layer_check(ldvrig_ldv_conformance)
