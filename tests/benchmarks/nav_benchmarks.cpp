// Speed of the navigation core (docs/benchmarks.md): mechanization and dead reckoning per IMU
// epoch, and reading a whole paper-scenario drive.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <numbers>

#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "ldvrig/nav/simulator/inverse_mechanization.hpp"
#include "ldvrig/nav/velocity_aided/dead_reckoning.hpp"
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"

using namespace ldvrig::nav;

namespace {

// One minute of a turning, pitching drive at 100 Hz with sensor errors.
const std::vector<ImuSample>& drive_minute() {
  static const std::vector<ImuSample> samples = [] {
    std::vector<ImuSample> out;
    NavState s;
    s.pos = {0.49, 1.97, 50.0};
    InverseMechanization synth(s);
    ImuErrorModel errors(ImuSpec{}, 1);
    for (int k = 1; k <= 6000; ++k) {
      NavState n;
      n.t = k * 0.01;
      n.q_b_n = Quat(dcm_from_euler({0.02 * std::sin(n.t), 0.0, 0.05 * n.t}));
      n.v_n = 10.0 * Vec3(-std::sin(0.05 * n.t), std::cos(0.05 * n.t), 0.0);
      n.pos = position_update(s.pos, s.v_n, n.v_n, 0.01);
      out.push_back(errors.apply(synth.next(n), 0.01));
      s = n;
    }
    return out;
  }();
  return samples;
}

void BM_Mechanization(benchmark::State& state) {
  const std::vector<ImuSample>& imu = drive_minute();
  for (auto _ : state) {
    NavState start;
    start.pos = {0.49, 1.97, 50.0};
    Strapdown ins(start);
    for (const ImuSample& s : imu) ins.update(s);
    benchmark::DoNotOptimize(ins.state());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(imu.size()));
}
BENCHMARK(BM_Mechanization)->Unit(benchmark::kMicrosecond);

void BM_DeadReckoning(benchmark::State& state) {
  const std::vector<ImuSample>& imu = drive_minute();
  const LdvInstallation model{LdvErrors{-0.005, -0.02, 0.0002, 0.0}, Vec3(0.1, 0.8, -0.3), 0.002};
  for (auto _ : state) {
    NavState start;
    start.pos = {0.49, 1.97, 50.0};
    DeadReckoner<LdvDeadReckoningSensor> dr(start, ConingSculling(), InstalledLdv(model));
    LdvSample ldv{0.0, 3.4, 3.3, true};
    for (const ImuSample& s : imu) {
      ldv.t = s.t;
      dr.update(s, std::span<const LdvSample>(&ldv, 1));
    }
    benchmark::DoNotOptimize(dr.state());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(imu.size()));
}
BENCHMARK(BM_DeadReckoning)->Unit(benchmark::kMicrosecond);

// A paper-scenario drive, simulated once into the temp folder and kept there.
std::filesystem::path paper_drive() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ldvrig-bench-paper-drive";
  if (!std::filesystem::exists(dir / "truth.csv")) {
    DriveWriter w(dir);
    simulate_drive(scenario_defaults("paper"), w);
    w.close();
  }
  return dir;
}

// Reading a whole paper-scenario drive.
template <class Record>
std::size_t read_records(const std::filesystem::path& dir) {
  DriveReader<Record> r(dir);
  Record x;
  std::size_t n = 0;
  while (r.next(x)) ++n;
  return n;
}

void BM_ReadPaperDrive(benchmark::State& state) {
  const std::filesystem::path dir = paper_drive();
  std::int64_t bytes = 0;
  for (const char* f : {"imu.csv", "ldv.csv", "gnss.csv", "truth.csv"})
    bytes += static_cast<std::int64_t>(std::filesystem::file_size(dir / f));
  for (auto _ : state) {
    std::size_t n = read_records<ImuSample>(dir) + read_records<LdvSample>(dir) + read_records<GnssFix>(dir) +
                    read_records<TruthSample>(dir);
    benchmark::DoNotOptimize(n);
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_ReadPaperDrive)->Unit(benchmark::kMillisecond)->Iterations(3);

// The whole calibration of a paper-scenario drive (reading, alignment, filter), per IMU epoch.
void BM_CalibratePaperDrive(benchmark::State& state) {
  const std::filesystem::path dir = paper_drive();
  std::int64_t epochs = 0;
  for (auto _ : state) {
    auto result = std::make_shared<CalibrationResult>();
    const NavRunResult r = run_navigation(dir, NavRunOptions{}, ldv_calibration_navigator(dir, CalibrationOptions{}, result));
    epochs = static_cast<std::int64_t>((r.duration_s + 780.0) * 100.0);
    benchmark::DoNotOptimize(result->ldv);
  }
  state.SetItemsProcessed(state.iterations() * epochs);
}
BENCHMARK(BM_CalibratePaperDrive)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
