/* The stream of PROTOCOL.md section 3 as the host sees it on the bulk endpoint: sequence from 0,
 * whole frames per 512-byte packet, the short packet that ends a transfer, the device's buffer and
 * its drop counter, START and STOP. */
#include <stdatomic.h>

#include "tests.h"

static ldvd_device dev;
static fake_port port;

/* A fresh device with a buffer of fifo_frames, streaming, with n frames made at the clock's now. */
static void streaming_with(uint32_t fifo_frames, uint32_t n) {
  fake_device(&dev, &port, fifo_frames);
  fake_start(&dev);
  for (uint32_t i = 0u; i < n; ++i) fake_measure(&dev, &port, 1);
}

/* n measurements one output period (1 ms) apart, delivering whatever the device sends. */
static void measure(uint32_t n) {
  for (uint32_t i = 0u; i < n; ++i) {
    port.now_us += 1000u;
    fake_measure(&dev, &port, (int32_t)i);
    fake_deliver(&dev);
  }
}

/* The sequence number of the k-th frame the host received. */
static uint32_t received_sequence(uint32_t k) {
  for (uint32_t p = 0u; p < port.packets; ++p) {
    const uint32_t n = port.lengths[p] / LDVD_FRAME_SIZE;
    if (k < n) return fake_sequence(&port, p, k);
    k -= n;
  }
  return 0xFFFFFFFFu;
}

/* The USB context for `us` microseconds: a poll and a delivery every 0.1 ms. */
static void run_usb_for(uint32_t us) {
  for (uint32_t t = 0u; t < us; t += 100u) {
    port.now_us += 100u;
    fake_deliver(&dev);
  }
}

static uint32_t frames_received(void) {
  uint32_t n = 0u;
  for (uint32_t p = 0u; p < port.packets; ++p) n += port.lengths[p] / LDVD_FRAME_SIZE;
  return n;
}

void test_nothing_is_sent_before_start(void) {
  fake_device(&dev, &port, 64u);
  measure(40u);
  CHECK_EQ(port.packets, 0u);
  CHECK_EQ(ldvd_get_status(&dev).frames_dropped, 0u);
}

void test_frames_go_whole_sixteen_to_a_packet_from_sequence_0(void) {
  streaming_with(64u, 40u);
  fake_deliver(&dev);
  fake_deliver(&dev);
  fake_deliver(&dev);
  CHECK_EQ(port.packets, 2u);
  CHECK_EQ(port.lengths[0], 512u);
  CHECK_EQ(port.lengths[1], 512u);
  for (uint32_t i = 0u; i < 32u; ++i) CHECK_EQ(fake_sequence(&port, i / 16u, i % 16u), i);
  CHECK_EQ(ldvd_get_status(&dev).frames_sent, 32u);
}

void test_a_transfer_ends_with_a_short_packet_within_10_ms_of_its_first_frame(void) {
  fake_device(&dev, &port, 64u);
  fake_start(&dev);
  fake_measure(&dev, &port, 1);
  const uint32_t made = port.now_us;
  for (uint32_t us = 0u; us < LDVD_SHORT_PACKET_LIMIT_US && port.packets == 0u; us += 100u) {
    port.now_us += 100u; /* polled every 0.1 ms */
    fake_deliver(&dev);
  }
  CHECK_EQ(port.packets, 1u);
  CHECK_EQ(port.lengths[0], LDVD_FRAME_SIZE); /* one frame: a short packet */
  CHECK(port.now_us - made <= LDVD_SHORT_PACKET_LIMIT_US);
  CHECK(port.now_us - made >= 5000u); /* not before the flush time: frames are gathered */
}

void test_at_a_high_rate_the_short_packet_still_comes_in_time(void) {
  fake_device(&dev, &port, 256u);
  fake_start(&dev);
  /* 20 frames each 0.1 ms (10 kHz), polled after each: full packets, then the short one is due. */
  uint32_t short_at = 0u;
  for (uint32_t i = 0u; i < 200u && short_at == 0u; ++i) {
    port.now_us += 100u;
    fake_measure(&dev, &port, 1);
    fake_deliver(&dev);
    if (port.packets > 0u && port.lengths[port.packets - 1u] < LDVD_PACKET_SIZE) short_at = port.now_us;
  }
  CHECK(short_at != 0u);
  CHECK(short_at - 1100u <= LDVD_SHORT_PACKET_LIMIT_US); /* the first frame was made at 1.1 ms */
  for (uint32_t p = 0u; p + 1u < port.packets; ++p) CHECK_EQ(port.lengths[p], LDVD_PACKET_SIZE);
  CHECK(port.lengths[port.packets - 1u] % LDVD_FRAME_SIZE == 0u);
}

void test_when_sixteen_wait_as_the_transfer_is_due_the_short_packet_takes_fifteen(void) {
  fake_device(&dev, &port, 64u);
  fake_start(&dev);
  fake_measure(&dev, &port, 1);
  ldvd_poll(&dev); /* the transfer opens: one frame waits */
  port.now_us += 6000u; /* it is due, and more have come */
  for (uint32_t i = 0u; i < 19u; ++i) fake_measure(&dev, &port, 1);
  ldvd_poll(&dev);
  CHECK_EQ(port.packets, 1u);
  CHECK_EQ(port.lengths[0], 15u * LDVD_FRAME_SIZE);
  fake_deliver(&dev); /* a new transfer: five wait, and it has just opened */
  CHECK_EQ(port.packets, 1u);
}

void test_a_backlog_goes_out_in_full_packets(void) {
  streaming_with(64u, 64u);
  port.now_us += 1000000u; /* the host comes back a second later: the frames are old */
  fake_deliver(&dev);
  fake_deliver(&dev);
  fake_deliver(&dev);
  fake_deliver(&dev);
  CHECK_EQ(port.packets, 4u);
  for (uint32_t p = 0u; p < 4u; ++p) CHECK_EQ(port.lengths[p], LDVD_PACKET_SIZE);
}

void test_a_zero_length_packet_ends_a_transfer_of_whole_packets(void) {
  streaming_with(64u, 16u);
  ldvd_poll(&dev);
  CHECK_EQ(port.lengths[0], 512u);
  run_usb_for(LDVD_SHORT_PACKET_LIMIT_US);
  CHECK_EQ(port.packets, 2u);
  CHECK_EQ(port.lengths[1], 0u);
}

void test_a_full_buffer_drops_the_newest_and_the_counter_equals_the_gap(void) {
  fake_device(&dev, &port, 32u);
  fake_start(&dev);
  port.refuse_writes = 1; /* the host does not read */
  for (uint32_t i = 0u; i < 45u; ++i) {
    port.now_us += 100u;
    fake_measure(&dev, &port, 1);
    ldvd_poll(&dev);
  }
  CHECK_EQ(ldvd_get_status(&dev).frames_dropped, 13u);
  port.refuse_writes = 0;
  for (uint32_t i = 0u; i < 15u; ++i) {
    port.now_us += 1000u;
    if (i == 5u) fake_measure(&dev, &port, 1);
    fake_deliver(&dev);
  }
  CHECK_EQ(frames_received(), 33u);
  /* The 32 kept are 0..31; the next frame made is 45: the gap is the 13 dropped. */
  for (uint32_t k = 0u; k < 32u; ++k) CHECK_EQ(received_sequence(k), k);
  CHECK_EQ(received_sequence(32u), 45u);
  CHECK_EQ(ldvd_get_status(&dev).frames_sent, 33u);
}

void test_a_lost_measurement_is_a_gap_and_counted(void) {
  fake_device(&dev, &port, 64u);
  fake_start(&dev);
  fake_measure(&dev, &port, 1);
  ldvd_on_measurement_lost(&dev, 4u);
  fake_measure(&dev, &port, 1);
  run_usb_for(LDVD_SHORT_PACKET_LIMIT_US);
  CHECK_EQ(port.lengths[0], 2u * LDVD_FRAME_SIZE);
  CHECK_EQ(fake_sequence(&port, 0u, 1u), 5u);
  CHECK_EQ(ldvd_get_status(&dev).frames_dropped, 4u);
}

void test_start_while_streaming_is_ignored(void) {
  streaming_with(64u, 3u);
  fake_start(&dev);
  for (uint32_t i = 0u; i < 3u; ++i) fake_measure(&dev, &port, 1);
  run_usb_for(LDVD_SHORT_PACKET_LIMIT_US);
  CHECK_EQ(port.lengths[0], 6u * LDVD_FRAME_SIZE);
  for (uint32_t i = 0u; i < 6u; ++i) CHECK_EQ(fake_sequence(&port, 0u, i), i);
}

void test_a_new_start_begins_at_0_and_drops_the_last_streams_frames(void) {
  streaming_with(64u, 5u);
  fake_stop(&dev);
  fake_measure(&dev, &port, 1); /* not made: stopped */
  fake_start(&dev);
  run_usb_for(LDVD_SHORT_PACKET_LIMIT_US);
  CHECK_EQ(port.packets, 0u); /* nothing of the last stream after START, nor before the first new frame */
  port.now_us += 1000u;
  fake_measure(&dev, &port, 1);
  run_usb_for(LDVD_SHORT_PACKET_LIMIT_US);
  CHECK_EQ(port.packets, 1u);
  CHECK_EQ(port.lengths[0], LDVD_FRAME_SIZE);
  CHECK_EQ(fake_sequence(&port, 0u, 0u), 0u);
}

void test_frames_made_before_stop_may_still_be_sent(void) {
  streaming_with(64u, 3u);
  fake_stop(&dev);
  run_usb_for(LDVD_SHORT_PACKET_LIMIT_US);
  CHECK_EQ(port.lengths[0], 3u * LDVD_FRAME_SIZE);
  CHECK_EQ(ldvd_get_status(&dev).flags & LDVD_STATUS_STREAMING, 0u);
}

void test_a_refused_write_is_tried_again(void) {
  streaming_with(64u, 16u);
  port.refuse_writes = 1;
  ldvd_poll(&dev);
  ldvd_bulk_in_done(&dev); /* a stray completion takes nothing */
  port.refuse_writes = 0;
  ldvd_poll(&dev);
  CHECK_EQ(port.packets, 1u);
  CHECK_EQ(port.lengths[0], 512u);
  CHECK_EQ(fake_sequence(&port, 0u, 0u), 0u);
}

void test_one_packet_at_a_time(void) {
  streaming_with(64u, 48u);
  ldvd_poll(&dev);
  ldvd_poll(&dev);
  CHECK_EQ(port.packets, 1u); /* the endpoint is busy until the packet is done */
  ldvd_bulk_in_done(&dev);
  ldvd_poll(&dev);
  CHECK_EQ(port.packets, 2u);
  CHECK_EQ(fake_sequence(&port, 1u, 0u), 16u);
}

void test_a_bus_reset_stops_the_stream(void) {
  streaming_with(64u, 16u);
  ldvd_poll(&dev);
  ldvd_bus_reset(&dev);
  CHECK_EQ(ldvd_get_status(&dev).flags, 0u);
  fake_measure(&dev, &port, 1);
  CHECK_EQ(ldvd_get_status(&dev).frames_sent, 0u);
  ldvd_poll(&dev); /* the frames the reset cut off are sent again */
  CHECK_EQ(port.packets, 2u);
  CHECK_EQ(fake_sequence(&port, 1u, 0u), 0u);
}

void test_the_test_pattern_carries_n_and_minus_n(void) {
  fake_device(&dev, &port, 64u);
  const ldvd_setup on = {LDVD_REQUEST_TYPE_OUT, LDVD_SET_TEST_PATTERN, 1u, 0u, 0u};
  CHECK_EQ(ldvd_control(&dev, &on, 0, 0u), 0u);
  fake_start(&dev);
  for (uint32_t i = 0u; i < 3u; ++i) fake_measure(&dev, &port, 1234);
  run_usb_for(LDVD_SHORT_PACKET_LIMIT_US);
  const uint8_t *f = port.bytes[0] + 2u * LDVD_FRAME_SIZE;
  CHECK_EQ(f[12], 2u);
  CHECK_EQ(f[16] | (f[17] << 8), 0xFFFEu);
  CHECK_EQ(f[22] & LDVD_FLAG_TEST_PATTERN, LDVD_FLAG_TEST_PATTERN);
}

void test_init_refuses_what_it_cannot_run(void) {
  static uint8_t memory[64u * LDVD_FRAME_SIZE];
  fake_device(&dev, &port, 64u);
  ldvd_config c = {0};
  c.identity = &fake_identity;
  c.port = dev.port;
  c.fifo_memory = memory;
  c.fifo_frames = 64u;
  CHECK_EQ(ldvd_init(&dev, &c), LDVD_OK);
  c.fifo_frames = 48u;
  CHECK_EQ(ldvd_init(&dev, &c), LDVD_BAD_FIFO);
  c.fifo_frames = 8u;
  CHECK_EQ(ldvd_init(&dev, &c), LDVD_BAD_FIFO);
  c.fifo_frames = 64u;
  c.flush_after_us = 10001u;
  CHECK_EQ(ldvd_init(&dev, &c), LDVD_BAD_TIMING);
  c.flush_after_us = 0u;
  c.initial_rate_hz = 50001u;
  CHECK_EQ(ldvd_init(&dev, &c), LDVD_BAD_TIMING);
  c.initial_rate_hz = 0u;
  c.port.micros = 0;
  CHECK_EQ(ldvd_init(&dev, &c), LDVD_BAD_PORT);
  c.port = dev.port;
  ldvd_identity bad = fake_identity;
  bad.serial = "";
  c.identity = &bad;
  CHECK_EQ(ldvd_init(&dev, &c), LDVD_BAD_IDENTITY);
}

void test_the_buffers_indices_wrap_at_2_to_the_32(void) {
  fake_device(&dev, &port, 32u);
  atomic_store(&dev.fifo.head, 0xFFFFFFF8u);
  atomic_store(&dev.fifo.tail, 0xFFFFFFF8u);
  atomic_store(&dev.restart_at, 0xFFFFFFF8u);
  fake_start(&dev);
  for (uint32_t i = 0u; i < 40u; ++i) fake_measure(&dev, &port, 1);
  CHECK_EQ(ldvd_get_status(&dev).frames_dropped, 8u);
  ldvd_poll(&dev);
  fake_deliver(&dev);
  CHECK_EQ(port.packets, 2u);
  CHECK_EQ(fake_sequence(&port, 1u, 15u), 31u);
}
