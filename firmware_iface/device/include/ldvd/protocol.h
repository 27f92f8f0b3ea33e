#ifndef LDVD_PROTOCOL_H
#define LDVD_PROTOCOL_H
/* The numbers of firmware_iface/PROTOCOL.md, version 1.0, as the device side needs them. */
#include <stdint.h>

#define LDVD_PROTOCOL_MAJOR 1u
#define LDVD_PROTOCOL_MINOR 0u

#define LDVD_VENDOR_ID 0x1209u  /* pid.codes */
#define LDVD_PRODUCT_ID 0x0001u /* pid.codes' test PID: development only */

#define LDVD_STREAM_ENDPOINT 0x81u /* bulk IN */
#define LDVD_PACKET_SIZE 512u      /* a high-speed bulk packet */
#define LDVD_FRAME_SIZE 32u
#define LDVD_FRAMES_PER_PACKET (LDVD_PACKET_SIZE / LDVD_FRAME_SIZE)
#define LDVD_SHORT_PACKET_LIMIT_US 10000u /* a transfer ends at the latest this long after its first frame */

#define LDVD_IDENTITY_SIZE 64u
#define LDVD_STATUS_SIZE 32u
#define LDVD_SERIAL_MAX 16u
#define LDVD_FIRMWARE_VERSION_MAX 16u

/* bmRequestType of the vendor requests (vendor, recipient device). */
#define LDVD_REQUEST_TYPE_IN 0xC0u
#define LDVD_REQUEST_TYPE_OUT 0x40u

/* bRequest. */
#define LDVD_IDENTIFY 0x01u
#define LDVD_START_STREAM 0x02u
#define LDVD_STOP_STREAM 0x03u
#define LDVD_SET_RATE 0x04u
#define LDVD_GET_STATUS 0x05u
#define LDVD_SET_TEST_PATTERN 0x06u

/* A frame's flags (offset 22). */
#define LDVD_FLAG_SIGNAL_LOST_1 0x0001u
#define LDVD_FLAG_SIGNAL_LOST_2 0x0002u
#define LDVD_FLAG_SATURATED_1 0x0004u
#define LDVD_FLAG_SATURATED_2 0x0008u
#define LDVD_FLAG_OVER_TEMPERATURE 0x0010u
#define LDVD_FLAG_TEST_PATTERN 0x0020u
#define LDVD_FLAGS_DEFINED 0x003Fu /* the rest are 0 */

/* GET_STATUS's flags (offset 12). */
#define LDVD_STATUS_STREAMING 0x0001u
#define LDVD_STATUS_TEST_PATTERN 0x0002u

#endif
