#ifndef LDVD_DEVICE_INTERNAL_H
#define LDVD_DEVICE_INTERNAL_H
/* What the device's files share and the integrator does not call. */
#include "ldvd/device.h"

/* USB context: the uptime brought up to the port's clock. */
void ldvdi_tick(ldvd_device *dev);

#endif
