// A records file that talks Modbus through a system header that every target finds: the records
// know no Modbus, so the layer check of a library holding this file must not link.
#include <modbus/modbus.h>

namespace ldvrig::rig {

void open_a_modbus_link_from_the_records() { modbus_free(modbus_new_tcp("127.0.0.1", 502)); }

}  // namespace ldvrig::rig
