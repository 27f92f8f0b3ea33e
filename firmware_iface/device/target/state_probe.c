/* One ldvd_device, so that check_target.py can read its size on the target (nm -S): the RAM a
 * firmware gives the library beside its buffer's frames. */
#include "ldvd/device.h"

ldvd_device ldvd_state_probe;
