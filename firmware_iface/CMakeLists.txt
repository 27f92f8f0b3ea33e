# firmware_iface: arrives with its issue (see ../shared/DESIGN.md).
