/* The vendor requests of PROTOCOL.md section 2 as a host sends them, and the STALL wherever the
 * page says: an unknown request, another direction, length, value or index than the table's,
 * SET_RATE out of range or while streaming. */
#include "ldvd/descriptors.h"
#include "tests.h"

static ldvd_device dev;
static fake_port port;
static uint8_t reply[64];

static int32_t request(uint8_t type, uint8_t code, uint16_t value, uint16_t index, uint16_t length) {
  const ldvd_setup setup = {type, code, value, index, length};
  return ldvd_control(&dev, &setup, reply, (uint16_t)sizeof reply);
}

static int32_t set_rate(uint32_t hz) {
  return request(LDVD_REQUEST_TYPE_OUT, LDVD_SET_RATE, (uint16_t)(hz & 0xFFFFu), (uint16_t)(hz >> 16), 0u);
}

void test_identify_answers_the_identity(void) {
  fake_device(&dev, &port, 64u);
  CHECK_EQ(request(LDVD_REQUEST_TYPE_IN, LDVD_IDENTIFY, 0u, 0u, 64u), 64u);
  uint8_t expected[LDVD_IDENTITY_SIZE];
  ldvd_encode_identity(&fake_identity, expected);
  for (uint32_t i = 0u; i < LDVD_IDENTITY_SIZE; ++i) CHECK_EQ(reply[i], expected[i]);
}

void test_a_request_off_the_table_is_stalled(void) {
  fake_device(&dev, &port, 64u);
  CHECK_EQ(request(LDVD_REQUEST_TYPE_IN, 0x07u, 0u, 0u, 8u), LDVD_STALL);      /* unknown */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_OUT, 0x00u, 0u, 0u, 0u), LDVD_STALL);     /* unknown */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_OUT, LDVD_IDENTIFY, 0u, 0u, 0u), LDVD_STALL);      /* wrong direction */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_IN, LDVD_START_STREAM, 0u, 0u, 0u), LDVD_STALL);   /* wrong direction */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_IN, LDVD_IDENTIFY, 0u, 0u, 63u), LDVD_STALL);      /* wrong length */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_IN, LDVD_GET_STATUS, 0u, 0u, 64u), LDVD_STALL);    /* wrong length */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_OUT, LDVD_START_STREAM, 0u, 0u, 4u), LDVD_STALL);  /* data where none is */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_IN, LDVD_IDENTIFY, 1u, 0u, 64u), LDVD_STALL);      /* wrong value */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_OUT, LDVD_STOP_STREAM, 0u, 1u, 0u), LDVD_STALL);   /* wrong index */
  CHECK_EQ(request(LDVD_REQUEST_TYPE_OUT, LDVD_SET_TEST_PATTERN, 2u, 0u, 0u), LDVD_STALL);
  CHECK_EQ(request(0x41u, LDVD_START_STREAM, 0u, 0u, 0u), LDVD_STALL);          /* recipient interface */
  CHECK_EQ(request(0xC1u, LDVD_IDENTIFY, 0u, 0u, 64u), LDVD_STALL);
  CHECK_EQ(request(0x00u, 0x09u, 1u, 0u, 0u), LDVD_STALL); /* a standard request the stack serves */
  /* A stall changes nothing: the device still streams nothing and answers. */
  CHECK_EQ(ldvd_get_status(&dev).flags, 0u);
  CHECK_EQ(request(LDVD_REQUEST_TYPE_IN, LDVD_IDENTIFY, 0u, 0u, 64u), 64u);
}

void test_a_reply_larger_than_the_buffer_is_stalled(void) {
  fake_device(&dev, &port, 64u);
  const ldvd_setup setup = {LDVD_REQUEST_TYPE_IN, LDVD_IDENTIFY, 0u, 0u, 64u};
  CHECK_EQ(ldvd_control(&dev, &setup, reply, 32u), LDVD_STALL);
}

void test_set_rate_takes_1_to_the_maximum_while_stopped(void) {
  fake_device(&dev, &port, 64u);
  CHECK_EQ(ldvd_rate_hz(&dev), 1000u);
  CHECK_EQ(set_rate(0u), LDVD_STALL);
  CHECK_EQ(set_rate(1u), 0u);
  CHECK_EQ(port.rate_set, 1u);
  CHECK_EQ(set_rate(50000u), 0u); /* the identity's maximum, over both 16-bit halves */
  CHECK_EQ(ldvd_rate_hz(&dev), 50000u);
  CHECK_EQ(set_rate(50001u), LDVD_STALL);
  CHECK_EQ(ldvd_rate_hz(&dev), 50000u);
  fake_start(&dev);
  CHECK_EQ(set_rate(2000u), LDVD_STALL); /* while streaming */
  fake_stop(&dev);
  port.refuse_rate = 1;
  CHECK_EQ(set_rate(2000u), LDVD_STALL); /* the firmware cannot */
  CHECK_EQ(ldvd_rate_hz(&dev), 50000u);
}

void test_get_status_says_the_state(void) {
  fake_device(&dev, &port, 64u);
  ldvd_set_temperature(&dev, 3150);
  port.now_us += 2500000u;
  CHECK_EQ(request(LDVD_REQUEST_TYPE_OUT, LDVD_SET_TEST_PATTERN, 1u, 0u, 0u), 0u);
  fake_start(&dev);
  CHECK_EQ(request(LDVD_REQUEST_TYPE_IN, LDVD_GET_STATUS, 0u, 0u, 32u), 32u);
  CHECK_EQ(reply[12], LDVD_STATUS_STREAMING | LDVD_STATUS_TEST_PATTERN);
  CHECK_EQ(reply[14] | (reply[15] << 8), 3150u);
  CHECK_EQ(reply[16] | (reply[17] << 8) | (reply[18] << 16), 2500u); /* uptime, ms */
  CHECK_EQ(reply[8] | (reply[9] << 8), 1000u);
  fake_stop(&dev);
  CHECK_EQ(request(LDVD_REQUEST_TYPE_OUT, LDVD_SET_TEST_PATTERN, 0u, 0u, 0u), 0u);
  CHECK_EQ(ldvd_get_status(&dev).flags, 0u);
}

void test_uptime_runs_on_over_the_clock_wrap(void) {
  fake_device(&dev, &port, 64u);
  for (uint32_t i = 0u; i < 3u; ++i) {
    port.now_us += 1500000000u; /* 25 minutes a step: the third passes the clock's wrap */
    ldvd_poll(&dev);
  }
  CHECK_EQ(ldvd_get_status(&dev).uptime_ms, 4500000u);
}

void test_get_descriptor_serves_the_descriptors(void) {
  fake_device(&dev, &port, 64u);
  CHECK_EQ(request(0x80u, 0x06u, 0x0100u, 0u, 64u), 18u);
  CHECK_EQ(reply[0], 18u);
  CHECK_EQ(request(0x80u, 0x06u, 0x0200u, 0u, 9u), 9u); /* the host asks for the header first */
  CHECK_EQ(request(0x80u, 0x06u, 0x0200u, 0u, 255u), LDVD_CONFIGURATION_DESCRIPTOR_SIZE);
  CHECK_EQ(request(0x80u, 0x06u, 0x0300u, 0u, 255u), 4u);
  CHECK_EQ(request(0x80u, 0x06u, 0x0303u, 0x0409u, 255u), 2u + 2u * 13u); /* the serial, as IDENTIFY's */
  CHECK(reply[2] == 'L' && reply[26] == '1');
  CHECK_EQ(request(0x80u, 0x06u, 0x0304u, 0x0409u, 255u), LDVD_STALL);
  CHECK_EQ(request(0x80u, 0x06u, 0x0600u, 0u, 10u), LDVD_STALL); /* the device qualifier is the stack's */
}
