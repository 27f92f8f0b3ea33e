#pragma once
// The IMU's errors as a data sheet states them: the filters' noise and bias priors, and what the
// simulator draws a drive's IMU errors from.
namespace ldvrig::nav {

struct ImuSpec {
  double gyro_bias_deg_h = 0.003;   // per axis, magnitude; sign drawn per axis from the seed
  double accel_bias_ug = 50.0;      // per axis, magnitude; sign drawn per axis
  double arw_deg_rth = 0.0005;      // angle random walk, deg/sqrt(h) (ring-laser gyro class)
  double vrw_ug_rthz = 10.0;        // velocity random walk, ug/sqrt(Hz) (quartz accelerometer class)
  // Bias instability, a first-order Gauss-Markov process on top of the turn-on bias above: the
  // filters drive their bias states with its noise, 2 sigma^2 / tau (over a drive shorter than tau
  // the process decays little, and its decay is left out). The simulator's biases are constant.
  double gyro_bias_instability_deg_h = 0.0001;
  double accel_bias_instability_ug = 0.5;
  double bias_correlation_s = 3600.0;
};

}  // namespace ldvrig::nav
