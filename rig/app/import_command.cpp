// ldvrig import: a drive folder (docs/drive-format.md) from a recorder's files.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "finite_checks.hpp"
#include "ldvrig/nav/importers/checked_import.hpp"
#include "ldvrig/nav/importers/kf_gins_text.hpp"
#include "ldvrig/nav/importers/matlab_columns.hpp"
#include "ldvrig/nav/importers/novatel_ascii.hpp"
#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/nav_files/matlab_mapping_file.hpp"
#include "progress_bar.hpp"

namespace ldvrig::app {

namespace {

struct ImportOptions {
  std::vector<std::filesystem::path> sources;
  std::filesystem::path out;
  std::optional<double> static_s;
  std::optional<std::filesystem::path> imu_spec;
  std::optional<std::vector<double>> antenna;
  std::optional<std::string> imu_type;
  bool skip_bad_lines = false;
};

// Reads the sources through a CheckedImport into the folder's files; returns what the format's
// reader reports, as drive.json's generator.import keeps it.
using Importer = std::function<nlohmann::json(nav::GpsTimeLine&, nav::DriveSink&, nav::ImportProgress&)>;

// The drive is written under a temporary name beside OUT and takes OUT's place only when whole.
void run_import(const std::string& format, const ImportOptions& o, const Importer& importer, const GlobalOptions& global) {
  rig::ImportedDrive drive;
  if (o.imu_spec) drive.imu = rig::read_imu_spec_file(*o.imu_spec);
  if (o.antenna) drive.gnss_antenna_b = nav::Vec3((*o.antenna)[0], (*o.antenna)[1], (*o.antenna)[2]);
  const std::string suffix = "-" + std::to_string(getpid());
  const std::filesystem::path partial = o.out.string() + ".partial" + suffix, old = o.out.string() + ".old" + suffix;
  std::filesystem::remove_all(partial);
  try {
    nav::DriveWriter writer(partial);  // imu.csv, gnss.csv; truth.csv and odo.csv where the sources have them
    nav::CheckedImport checked(writer);
    nav::GpsTimeLine time_line;
    rig::ProgressBar bar("import " + format, !global.quiet);
    nav::ImportProgress progress(o.sources, bar.reporter());
    nlohmann::json report = importer(time_line, checked, progress);
    writer.close();
    bar.finish();

    const nav::ImportCounts& n = checked.counts();
    if (n.imu < 2) throw nav::DriveFormatError(fmt::format("the sources hold {} IMU samples: nothing to align or navigate with", n.imu));
    if (n.gnss == 0) throw nav::DriveFormatError("the sources hold no GNSS position: a drive needs its fixes (gnss.csv)");
    const double span_s = *n.last_imu_t - *n.first_imu_t;
    // A logger's times are decimals of a large number of seconds: 100 Hz reads as 99.9999999 Hz.
    drive.imu_rate_hz = std::round(1000.0 / *checked.imu_interval_s()) / 1000.0;
    if (!(*drive.imu_rate_hz >= 1.0 && *drive.imu_rate_hz <= 100000.0))  // drive.json's bounds: a drive no command could read
      throw nav::DriveFormatError(fmt::format("the IMU's median interval of {:g} s is a rate of {:g} Hz, outside 1 Hz .. 100 kHz: "
                                              "not an IMU's times (seconds in another unit?)",
                                              *checked.imu_interval_s(), *drive.imu_rate_hz));
    if (n.odometer >= 2) {
      // Its mean rate, to a thousandth of a hertz, within drive.json's bounds (a calibration
      // integrates the speed's noise at it).
      const double odometer_span_s = *n.last_odometer_t - *n.first_odometer_t;
      drive.odometer_rate_hz = std::clamp(std::round(1000.0 * static_cast<double>(n.odometer - 1) / odometer_span_s) / 1000.0, 1.0, 100000.0);
    }
    if (o.static_s) {
      drive.static_s = *o.static_s;
    } else if (const std::optional<double> found = checked.found_static_s(); found && *found >= 10.0) {
      drive.static_s = std::floor(*found * 10.0) / 10.0;
    } else {
      throw nav::DriveFormatError(
          found ? fmt::format("the vehicle stands for only {:.1f} s at the start, too short to align: give --static-s if it stood longer", *found)
                : "the IMU never leaves its first standstill: no drive to navigate (give --static-s to set the alignment's end)");
    }
    if (!(drive.static_s < span_s))
      throw nav::DriveFormatError(fmt::format("--static-s {} s reaches past the IMU's {:.1f} s: nothing left to navigate", drive.static_s, span_s));
    report["format"] = format;
    nlohmann::json sources = nlohmann::json::array();
    for (const auto& s : o.sources) sources.push_back(std::filesystem::absolute(s).string());
    report["sources"] = sources;
    report["records"] = {{"imu", n.imu}, {"gnss", n.gnss}, {"reference", n.reference}, {"odometer", n.odometer}};
    report["imu_span_s"] = {{"from_t", *n.first_imu_t}, {"to_t", *n.last_imu_t}};
    report["static_s_from"] = o.static_s ? "--static-s" : "the IMU's first standstill";
    drive.import_report = report;
    rig::write_json_file(partial / "drive.json", rig::imported_drive_json(drive, global.command_line));

    std::fprintf(stderr,
                 "import: %zu IMU samples over %.1f s at %.4g Hz, %zu GNSS fixes, %zu reference records, %zu odometer speeds; static %.1f s "
                 "(%s)\n",
                 n.imu, span_s, *drive.imu_rate_hz, n.gnss, n.reference, n.odometer, drive.static_s,
                 o.static_s ? "given" : "found from the IMU");
    if (!drive.imu)
      std::fprintf(stderr, "import: NOTE: no --imu-spec: drive.json gives no IMU data sheet, and the navigation commands will assume "
                           "the paper's navigation-grade unit\n");
  } catch (...) {
    std::filesystem::remove_all(partial);
    throw;
  }
  if (std::filesystem::exists(o.out)) std::filesystem::rename(o.out, old);
  std::filesystem::rename(partial, o.out);
  std::filesystem::remove_all(old);
  fmt::print("wrote {}\n", o.out.string());
}

void add_common_options(CLI::App* cmd, ImportOptions& o) {
  cmd->add_option("--out", o.out, "Drive folder to write (replaced only when the import is whole)")->required();
  cmd->add_option("--static-s", o.static_s, "The standstill at the start, s from the first IMU sample (else found from the IMU)")
      ->check(finite_in(1.0, 86400.0));
  cmd->add_option("--imu-spec", o.imu_spec, "A JSON file holding drive.json's imu section: the IMU's data sheet (docs/drive-format.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--antenna-m", o.antenna, "The GNSS antenna from the IMU in b (x right, y forward, z up): X,Y,Z")
      ->expected(3)->delimiter(',')->check(finite_in(-10.0, 10.0));
}

}  // namespace

void add_import_command(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand(
      "import", "A drive folder from a recorder's files: imu.csv, gnss.csv, truth.csv (the reference solution, where the sources hold one)\n"
                "and drive.json, every number checked, the sources' clocks on one GPS time line (docs/drive-format.md, \"Importing\").");
  cmd->require_subcommand(1);

  auto kf = std::make_shared<ImportOptions>();
  CLI::App* kf_cmd = cmd->add_subcommand("kf-gins", "KF-GINS's text files (github i2Nav-WHU/KF-GINS): IMU increments, GNSS positions, and a reference");
  kf_cmd->add_option("sources", kf->sources, "IMU.txt GNSS.txt [REFERENCE.nav]")->required()->expected(2, 3)->check(CLI::ExistingFile);
  add_common_options(kf_cmd, *kf);
  kf_cmd->callback([kf, &global] {
    run_import("kf-gins", *kf, [&](nav::GpsTimeLine& line, nav::DriveSink& out, nav::ImportProgress& progress) {
      nav::KfGinsFiles files{kf->sources[0], kf->sources[1], std::nullopt};
      if (kf->sources.size() == 3) files.reference = kf->sources[2];
      nav::import_kf_gins(files, line, out, &progress);
      return nlohmann::json::object();
    }, global);
  });

  auto mat = std::make_shared<ImportOptions>();
  CLI::App* mat_cmd = cmd->add_subcommand(
      "matlab", "MATLAB files (v5, through libmatio), the variables named by a mapping file (TOML: docs/drive-format.md)");
  mat_cmd->add_option("mapping", mat->sources, "MAPPING.toml (its MAT files named relative to it)")->required()->expected(1)
      ->check(CLI::ExistingFile);
  add_common_options(mat_cmd, *mat);
  mat_cmd->callback([mat, &global] {
    const nav::MatlabMapping mapping = rig::read_matlab_mapping(mat->sources.front());
    run_import("matlab", *mat, [&](nav::GpsTimeLine& line, nav::DriveSink& out, nav::ImportProgress&) {
      nav::import_matlab(mapping, line, out);
      nlohmann::json files = {{"imu", mapping.imu.file.string()}, {"gnss", mapping.gnss.file.string()}};
      if (mapping.reference) files["reference"] = mapping.reference->file.string();
      if (mapping.odometer) files["odometer"] = mapping.odometer->file.string();
      return nlohmann::json{{"mat_files", files}};
    }, global);
  });

  auto nv = std::make_shared<ImportOptions>();
  CLI::App* nv_cmd = cmd->add_subcommand(
      "novatel", "NovAtel OEM ASCII logs: RAWIMUSXA/RAWIMUSA, BESTPOSA, BESTVELA, INSPVAXA/INSPVAA/INSPVASA (the reference)");
  nv_cmd->add_option("logs", nv->sources, "LOG.ASC... (in time order where one log type spans several)")->required()->check(CLI::ExistingFile);
  add_common_options(nv_cmd, *nv);
  nv_cmd->add_option("--imu-type", nv->imu_type, "The IMU, by NovAtel's code or name (RAWIMUSA does not say; RAWIMUSXA must agree)");
  nv_cmd->add_flag("--skip-bad-lines", nv->skip_bad_lines, "Drop a line whose checksum is wrong (counted and named) instead of refusing the log");
  nv_cmd->callback([nv, &global] {
    run_import("novatel", *nv, [&](nav::GpsTimeLine& line, nav::DriveSink& out, nav::ImportProgress& progress) {
      const nav::NovatelImportReport r =
          nav::import_novatel_ascii(nv->sources, {nv->imu_type, nv->skip_bad_lines}, line, out, &progress);
      for (const std::string& bad : r.bad_lines) std::fprintf(stderr, "import: skipped %s\n", bad.c_str());
      nlohmann::json j = {{"logs_read", r.logs_read}, {"logs_skipped", r.logs_skipped}, {"other_lines", r.other_lines},
                          {"bad_lines", r.bad_lines}, {"fixes_without_solution", r.fixes_without_solution},
                          {"reference_without_solution", r.reference_without_solution},
                          {"velocities_not_used", r.velocities}};
      if (r.imu_type) j["imu_type"] = {{"code", r.imu_type->code}, {"name", r.imu_type->name}};
      return j;
    }, global);
  });
}

}  // namespace ldvrig::app
