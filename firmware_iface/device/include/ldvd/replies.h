#ifndef LDVD_REPLIES_H
#define LDVD_REPLIES_H
/* The replies of IDENTIFY (64 bytes) and GET_STATUS (32 bytes), PROTOCOL.md section 2, and what
 * the device says in them. Reentrant, no state. */
#include <stdint.h>

#include "ldvd/protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the device is: the integrator's, read by the library for as long as it runs. */
typedef struct ldvd_identity {
  const char *manufacturer;     /* string descriptor 1, printable ASCII */
  const char *product;          /* string descriptor 2 */
  const char *serial;           /* string descriptor 3 and IDENTIFY: 1 to 16 printable ASCII characters */
  const char *firmware_version; /* 0 to 16 printable ASCII characters */
  uint16_t hardware_revision;
  float wavelength_nm;          /* the laser's, e.g. 532.0 */
  float design_inclination_deg; /* theta_d, e.g. 70.0 */
  float factory_dtheta1_deg;    /* the factory calibration the device carries */
  float factory_dtheta2_deg;
  float factory_scale;
  uint32_t max_rate_hz;    /* the highest output rate, at least 1 */
  uint16_t resolution_mhz; /* Doppler frequency per count of the frames, mHz, at least 1 */
} ldvd_identity;

typedef struct ldvd_status {
  uint32_t frames_sent;    /* since power-up */
  uint32_t frames_dropped; /* the device's buffer was full */
  uint32_t rate_hz;
  uint16_t flags;          /* LDVD_STATUS_STREAMING, LDVD_STATUS_TEST_PATTERN */
  int16_t temperature_centi_c;
  uint32_t uptime_ms;
} ldvd_status;

void ldvd_encode_identity(const ldvd_identity *id, uint8_t out[LDVD_IDENTITY_SIZE]);
void ldvd_encode_status(const ldvd_status *s, uint8_t out[LDVD_STATUS_SIZE]);

/* 1 when the identity can be said as PROTOCOL.md asks (strings present, printable, not too long;
 * a rate and a resolution), else 0. */
int ldvd_identity_valid(const ldvd_identity *id);

#ifdef __cplusplus
}
#endif

#endif
