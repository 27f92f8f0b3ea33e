// The device-to-host clock mapping, against synthetic arrivals with a known drift, offset and
// latency (never negative, sometimes large).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ldvrig/firmware_iface/clock_sync.hpp"

using ldvrig::firmware_iface::ClockSync;

TEST(ClockSync, FollowsOffsetAndDriftAcrossTheWrapDespiteLatency) {
  const double drift = 60e-6, host0 = 5000.0;
  const std::uint32_t device0 = 4'290'000'000u;  // wraps after 5 s
  std::mt19937_64 rng(3);
  std::exponential_distribution<double> latency(1.0 / 0.002);  // 2 ms mean, a long tail
  ClockSync sync;
  double worst_late = 0.0;
  for (int k = 0; k < 3000; ++k) {  // 30 s at 100 transfers/s
    const double host_true = host0 + k * 0.01;
    const auto device = static_cast<std::uint32_t>(device0 + static_cast<std::uint64_t>(std::llround(k * 0.01 * (1.0 + drift) * 1e6)));
    sync.observe(device, host_true + 0.0003 + latency(rng));
    if (k > 1500) worst_late = std::max(worst_late, std::abs(sync.to_host(device) - host_true));
  }
  EXPECT_LT(worst_late, 0.0008);  // the latency floor (0.3 ms) plus the envelope's noise
  ASSERT_TRUE(sync.drift_ppm());
  EXPECT_NEAR(*sync.drift_ppm(), 60.0, 3.0);
}

TEST(ClockSync, NoDriftClaimedFromUnderTenSeconds) {
  ClockSync sync;
  for (int k = 0; k < 500; ++k) sync.observe(static_cast<std::uint32_t>(k * 10000), 1.0 + k * 0.01);
  EXPECT_FALSE(sync.drift_ppm());
  EXPECT_NEAR(sync.to_host(4990000), 1.0 + 4.99, 1e-9);
}
