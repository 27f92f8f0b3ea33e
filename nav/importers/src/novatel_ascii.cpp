#include "ldvrig/nav/importers/novatel_ascii.hpp"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ldvrig/nav/importers/checked_import.hpp"
#include "ldvrig/nav/importers/recorder_frames.hpp"
#include "ldvrig/nav/importers/text_source.hpp"

namespace ldvrig::nav {

std::uint32_t novatel_crc32(std::string_view text) {
  // zlib's CRC-32 is the same polynomial, reflected, with the register inverted before and after:
  // starting it from all ones and inverting its result gives NovAtel's.
  uLong crc = crc32(0xFFFFFFFFUL, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size()));
  return static_cast<std::uint32_t>(crc ^ 0xFFFFFFFFUL);
}

const std::vector<NovatelImuType>& novatel_imu_types() {
  constexpr double kFoot = 0.3048, kArcsec = std::numbers::pi / 180.0 / 3600.0;
  static const std::vector<NovatelImuType> types = {
      {1, "HG1700_AG11", 0x1p-33, 0x1p-27 * kFoot},  {4, "HG1700_AG17", 0x1p-33, 0x1p-26 * kFoot},
      {5, "HG1900_CA29", 0x1p-33, 0x1p-27 * kFoot},  {8, "LN200", 0x1p-19, 0x1p-14},
      {11, "HG1700_AG58", 0x1p-33, 0x1p-27 * kFoot}, {12, "HG1700_AG62", 0x1p-33, 0x1p-26 * kFoot},
      {13, "IMAR_FSAS", 0.1 * 0x1p-8 * kArcsec, 0.05 * 0x1p-15},
      {20, "HG1930_AA99", 0x1p-33, 0x1p-27 * kFoot}, {26, "ISA100C", 1e-9, 2e-8},
      {27, "HG1900_CA50", 0x1p-33, 0x1p-27 * kFoot}, {28, "HG1930_CA50", 0x1p-33, 0x1p-27 * kFoot},
      {52, "LITEF_MICROIMU", 1e-9, 2e-8},            {58, "HG4930_AN01", 0x1p-33, 0x1p-29},
  };
  return types;
}

const NovatelImuType& novatel_imu_type(std::string_view key) {
  int code = -1;
  const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), code);
  const bool numeric = ec == std::errc() && end == key.data() + key.size();
  std::string known;
  for (const NovatelImuType& t : novatel_imu_types()) {
    if ((numeric && t.code == code) || (!numeric && t.name == key)) return t;
    known += (known.empty() ? "" : ", ") + t.name + " (" + std::to_string(t.code) + ")";
  }
  throw std::invalid_argument("IMU type " + std::string(key) + " has no scale factors here; known: " + known);
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// One log line taken apart: its name, the header's week and seconds, and the body's fields.
struct LogLine {
  std::string name;
  double week = 0.0;  // as written: time_of() checks it is a week number before using it
  double seconds = 0.0;
  std::vector<std::string_view> body;
};

// The body's fields at the commas that lie outside quotes (a station name may hold a comma).
std::vector<std::string_view> body_fields(std::string_view body) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i <= body.size(); ++i) {
    if (i < body.size() && body[i] == '"') quoted = !quoted;
    if (i == body.size() || (body[i] == ',' && !quoted)) {
      out.push_back(body.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

class NovatelReader {
 public:
  NovatelReader(const NovatelImportOptions& options, GpsTimeLine& time_line, DriveSink& out, NovatelImportReport& report)
      : options_(options), time_line_(time_line), out_(out), report_(report) {
    if (options.imu_type) report_.imu_type = novatel_imu_type(*options.imu_type);
  }

  void read(const std::filesystem::path& path, ImportProgress* progress) {
    TextSource src(path, progress);
    while (src.next_line()) {
      std::optional<LogLine> log = parse(src);
      if (!log) continue;
      deliver(src, [&] { take(src, *log); });
    }
  }

 private:
  // The line as a log, checksum checked; none for a line that is no log, or a bad one skipped.
  std::optional<LogLine> parse(TextSource& src) {
    const std::string_view line = src.line();
    const char sync = line.front();
    if (sync != '#' && sync != '%') {
      ++report_.other_lines;
      return std::nullopt;
    }
    const std::size_t star = line.rfind('*'), semicolon = line.find(';');
    if (star == std::string_view::npos || semicolon == std::string_view::npos || semicolon > star)
      return bad(src, "no ';' between the header and the body, or no '*' before the checksum: not a whole log");
    const std::string_view crc_text = line.substr(star + 1);
    std::uint32_t stated = 0;
    const auto [end, ec] = std::from_chars(crc_text.data(), crc_text.data() + crc_text.size(), stated, 16);
    if (crc_text.size() != 8 || ec != std::errc() || end != crc_text.data() + crc_text.size())
      return bad(src, "the checksum \"" + std::string(crc_text) + "\" is not 8 hexadecimal digits");
    if (const std::uint32_t computed = novatel_crc32(line.substr(1, star - 1)); computed != stated) {
      char text[64];
      std::snprintf(text, sizeof text, "the line's CRC-32 is %08x, its checksum says %08x", computed, stated);
      return bad(src, std::string(text) + ": a corrupted line");
    }
    LogLine log;
    std::vector<std::string_view> header = body_fields(line.substr(1, semicolon - 1));
    log.name = std::string(header.front());
    // The long header: name, port, sequence, idle, time status, week, seconds, ...; the short: name, week, seconds.
    const std::size_t week_at = sync == '#' ? 5 : 1;
    if (header.size() < week_at + 2) src.fail(log.name + ": a header of " + std::to_string(header.size()) + " fields is too short");
    log.week = src.number(header[week_at], log.name + " header's week");
    log.seconds = src.number(header[week_at + 1], log.name + " header's seconds");
    log.body = body_fields(line.substr(semicolon + 1, star - semicolon - 1));
    return log;
  }

  std::optional<LogLine> bad(TextSource& src, const std::string& why) {
    if (!options_.skip_bad_lines) src.fail(why + " (--skip-bad-lines drops such lines)");
    report_.bad_lines.push_back(src.path().string() + ":" + std::to_string(src.line_number()) + ": " + why);
    return std::nullopt;
  }

  static void need(const TextSource& src, const LogLine& log, std::size_t fields) {
    if (log.body.size() < fields)
      src.fail(log.name + " has " + std::to_string(log.body.size()) + " fields, fewer than its " + std::to_string(fields));
  }

  double time_of(const TextSource& src, const LogLine& log, double week_field, double seconds) {
    if (!(week_field >= 1.0 && week_field < 10000.0 && week_field == std::floor(week_field)))
      src.fail(log.name + ": GPS week " + std::to_string(week_field) + " is not a week number (the receiver had no time yet?)");
    if (!(seconds >= 0.0 && seconds < kSecondsPerGpsWeek))
      src.fail(log.name + ": " + std::to_string(seconds) + " seconds of week lie outside 0 .. 604800");
    return time_line_.from_week(static_cast<int>(week_field), seconds);
  }

  void take(TextSource& src, const LogLine& log) {
    const auto n = [&](std::size_t i, const char* what) { return src.number(log.body[i], log.name + " " + what); };
    if (log.name == "RAWIMUSXA" || log.name == "RAWIMUSA") {
      const bool extended = log.name == "RAWIMUSXA";
      const std::size_t at = extended ? 2 : 0;
      need(src, log, at + 9);
      if (extended) {
        const NovatelImuType& stated = novatel_imu_type(log.body[1]);
        if (report_.imu_type && report_.imu_type->code != stated.code)
          src.fail("RAWIMUSXA says IMU type " + stated.name + ", and the import was told " + report_.imu_type->name);
        report_.imu_type = stated;
      } else if (!report_.imu_type) {
        src.fail("RAWIMUSA does not say which IMU it is: give --imu-type (the scale factors depend on it)");
      }
      const NovatelImuType& type = *report_.imu_type;
      // Counts in the order z, -y, x for the accelerometers, then for the gyros.
      const Vec3 accel(n(at + 5, "x accel"), -n(at + 4, "-y accel"), n(at + 3, "z accel"));
      const Vec3 gyro(n(at + 8, "x gyro"), -n(at + 7, "-y gyro"), n(at + 6, "z gyro"));
      ImuSample s;
      s.t = time_of(src, log, n(at, "week"), n(at + 1, "seconds"));
      s.dtheta = gyro * type.gyro_rad_per_count;
      s.dv = accel * type.accel_mps_per_count;
      out_.imu(s);
    } else if (log.name == "BESTPOSA") {
      need(src, log, 10);
      if (log.body[0] != "SOL_COMPUTED") {
        ++report_.fixes_without_solution;
        return;
      }
      if (log.body[6] != "WGS84")
        src.fail("BESTPOSA in datum " + std::string(log.body[6]) + ": ldvrig's drives are on WGS84");
      GnssFix f;
      f.t = time_of(src, log, log.week, log.seconds);
      // The height is above mean sea level; the undulation takes it to the ellipsoid.
      f.pos = {n(2, "latitude") * kDeg, n(3, "longitude") * kDeg, n(4, "height") + n(5, "undulation")};
      f.sigma_enu = Vec3(n(8, "longitude sigma"), n(7, "latitude sigma"), n(9, "height sigma"));
      out_.gnss(f);
    } else if (log.name == "BESTVELA") {
      need(src, log, 7);
      for (std::size_t i = 2; i <= 6; ++i) (void)n(i, "field");
      ++report_.velocities;
    } else if (log.name == "INSPVAXA") {
      need(src, log, 21);
      if (!good_ins(log.body[0])) {
        ++report_.reference_without_solution;
        return;
      }
      TruthSample r;
      r.t = time_of(src, log, log.week, log.seconds);
      r.pos = {n(2, "latitude") * kDeg, n(3, "longitude") * kDeg, n(4, "height") + n(5, "undulation")};
      r.v_n = Vec3(n(7, "east velocity"), n(6, "north velocity"), n(8, "up velocity"));
      r.attitude = euler_from_span(n(9, "roll") * kDeg, n(10, "pitch") * kDeg, n(11, "azimuth") * kDeg);
      out_.truth(r);
    } else if (log.name == "INSPVAA" || log.name == "INSPVASA") {
      need(src, log, 12);
      if (!good_ins(log.body[11])) {
        ++report_.reference_without_solution;
        return;
      }
      TruthSample r;
      r.t = time_of(src, log, n(0, "week"), n(1, "seconds"));
      r.pos = {n(2, "latitude") * kDeg, n(3, "longitude") * kDeg, n(4, "height")};  // above the ellipsoid
      r.v_n = Vec3(n(6, "east velocity"), n(5, "north velocity"), n(7, "up velocity"));
      r.attitude = euler_from_span(n(8, "roll") * kDeg, n(9, "pitch") * kDeg, n(10, "azimuth") * kDeg);
      out_.truth(r);
    } else {
      ++report_.logs_skipped[log.name];
      return;
    }
    ++report_.logs_read[log.name];
  }

  static bool good_ins(std::string_view status) {
    return status == "INS_SOLUTION_GOOD" || status == "INS_SOLUTION_FREE" || status == "INS_ALIGNMENT_COMPLETE";
  }

  const NovatelImportOptions& options_;
  GpsTimeLine& time_line_;
  DriveSink& out_;
  NovatelImportReport& report_;
};

}  // namespace

NovatelImportReport import_novatel_ascii(const std::vector<std::filesystem::path>& logs, const NovatelImportOptions& options,
                                         GpsTimeLine& time_line, DriveSink& out, ImportProgress* progress) {
  NovatelImportReport report;
  NovatelReader reader(options, time_line, out, report);
  for (const std::filesystem::path& p : logs) reader.read(p, progress);
  return report;
}

}  // namespace ldvrig::nav
