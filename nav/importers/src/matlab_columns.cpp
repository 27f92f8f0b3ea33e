#include "ldvrig/nav/importers/matlab_columns.hpp"

#include <matio.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "ldvrig/nav/drive_files/csv_reader.hpp"
#include "ldvrig/nav/importers/recorder_frames.hpp"

namespace ldvrig::nav {

namespace {

using MatFile = std::unique_ptr<mat_t, int (*)(mat_t*)>;
using MatVar = std::unique_ptr<matvar_t, void (*)(matvar_t*)>;

template <class T>
void append(const matvar_t* v, std::size_t n, std::vector<double>& out) {
  const T* data = static_cast<const T*>(v->data);
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<double>(data[i]));
}

// One MAT file, open while its columns are read.
class MatFileColumns {
 public:
  explicit MatFileColumns(const std::filesystem::path& path) : path_(path), file_(Mat_Open(path.c_str(), MAT_ACC_RDONLY), Mat_Close) {
    if (!file_) throw DriveFormatError(path.string() + ": not a MAT file libmatio can open");
  }

  // The named column as doubles, negated where the name starts with '-'.
  std::vector<double> column(const std::string& spec, const char* role) {
    const bool negate = spec.starts_with("-");
    const std::string name = negate ? spec.substr(1) : spec;
    const std::string top = name.substr(0, name.find('.'));
    MatVar var(Mat_VarRead(file_.get(), top.c_str()), Mat_VarFree);
    if (!var) fail(spec, role, "no such variable (the file holds " + variable_names() + "; a file cut short holds fewer)");
    const matvar_t* v = var.get();
    for (std::size_t from = top.size(); from < name.size();) {
      const std::size_t dot = name.find('.', from + 1);
      const std::string field = name.substr(from + 1, dot == std::string::npos ? std::string::npos : dot - from - 1);
      if (v->class_type != MAT_C_STRUCT) fail(spec, role, "not a struct, so it has no field " + field);
      v = Mat_VarGetStructFieldByName(const_cast<matvar_t*>(v), field.c_str(), 0);
      if (v == nullptr) fail(spec, role, "no field " + field);
      from = dot == std::string::npos ? name.size() : dot;
    }
    if (v->rank != 2 || (v->dims[0] != 1 && v->dims[1] != 1) || v->isComplex)
      fail(spec, role, "not a real vector (a 1 x N or N x 1 array)");
    const std::size_t n = v->dims[0] * v->dims[1];
    std::vector<double> out;
    out.reserve(n);
    switch (v->class_type) {
      case MAT_C_DOUBLE: append<double>(v, n, out); break;
      case MAT_C_SINGLE: append<float>(v, n, out); break;
      case MAT_C_INT32: append<mat_int32_t>(v, n, out); break;
      case MAT_C_UINT32: append<mat_uint32_t>(v, n, out); break;
      case MAT_C_INT64: append<mat_int64_t>(v, n, out); break;
      case MAT_C_INT16: append<mat_int16_t>(v, n, out); break;
      case MAT_C_UINT16: append<mat_uint16_t>(v, n, out); break;
      case MAT_C_INT8: append<mat_int8_t>(v, n, out); break;
      case MAT_C_UINT8: append<mat_uint8_t>(v, n, out); break;  // also MATLAB's logical arrays
      default: fail(spec, role, "not a numeric array");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(out[i])) fail(spec, role, "element " + std::to_string(i + 1) + " is " + std::to_string(out[i]) + ": not finite");
      if (negate) out[i] = -out[i];
    }
    return out;
  }

  // The names of the file's variables that can be read, for an error.
  std::string variable_names() {
    std::string names;
    Mat_Rewind(file_.get());
    while (matvar_t* info = Mat_VarReadNextInfo(file_.get())) {
      names += (names.empty() ? "" : ", ") + std::string(info->name ? info->name : "?");
      Mat_VarFree(info);
    }
    return names.empty() ? "none" : names;
  }

  [[noreturn]] void fail(const std::string& spec, const char* role, const std::string& what) const {
    throw DriveFormatError(path_.string() + ": " + spec + " (" + role + "): " + what);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  MatFile file_;
};

// The columns of one record, all of the time column's length.
struct Columns {
  std::vector<std::vector<double>> c;
  std::size_t rows = 0;
};

Columns read_columns(const std::filesystem::path& file, const std::vector<std::pair<std::string, const char*>>& specs) {
  MatFileColumns mat(file);
  Columns out;
  for (const auto& [spec, role] : specs) {
    out.c.push_back(mat.column(spec, role));
    if (out.c.size() == 1) out.rows = out.c.front().size();
    if (out.c.back().size() != out.rows)
      mat.fail(spec, role, std::to_string(out.c.back().size()) + " elements, and the time " + specs.front().first + " has " +
                               std::to_string(out.rows));
  }
  return out;
}

using Specs = std::vector<std::pair<std::string, const char*>>;

// Each row of a record (its columns read, the first its time) handed to f(columns, row, t) with
// its time on the time line; a row f refuses is an error "file: row N (t = ...): why", as a drive
// reader would name it.
template <class F>
void for_each_row(const std::filesystem::path& file, const Specs& specs, GpsTimeLine& line, F&& f) {
  const Columns c = read_columns(file, specs);
  GpsTimeLine::WeeklessSource clock(line);
  for (std::size_t i = 0; i < c.rows; ++i) {
    const double t = clock.from_seconds(c.c[0][i]);
    try {
      f(c, i, t);
    } catch (const std::invalid_argument& e) {
      throw DriveFormatError(file.string() + ": row " + std::to_string(i + 1) + " (t = " + std::to_string(t) + "): " + e.what());
    }
  }
}

void import_imu(const MatlabImu& m, GpsTimeLine& line, DriveSink& out) {
  const Specs specs{{m.t, "t"}, {m.gyro[0], "gyro_x"}, {m.gyro[1], "gyro_y"}, {m.gyro[2], "gyro_z"},
                    {m.accel[0], "accel_x"}, {m.accel[1], "accel_y"}, {m.accel[2], "accel_z"}};
  double last_t = 0.0;
  for_each_row(m.file, specs, line, [&](const Columns& c, std::size_t i, double t) {
    const auto at = [&](std::size_t k) -> std::pair<Vec3, Vec3> {  // evaluated: an Eigen expression would outlive its operands
      return {Vec3(c.c[1][k], c.c[2][k], c.c[3][k]) * m.gyro_to_si, Vec3(c.c[4][k], c.c[5][k], c.c[6][k]) * m.accel_to_si};
    };
    const auto [w, f] = at(i);
    ImuSample s{t, w, f};
    if (m.rates) {
      // The trapezoid over the interval before; the first sample, which has none, the rate times the next.
      const double dt = i > 0 ? t - last_t : (c.rows > 1 ? c.c[0][1] - c.c[0][0] : 0.0);
      const auto [w0, f0] = at(i > 0 ? i - 1 : 0);
      s.dtheta = 0.5 * (w0 + w) * dt;
      s.dv = 0.5 * (f0 + f) * dt;
    }
    out.imu(s);
    last_t = t;
  });
}

// The first columns of a record of positions: time, latitude, longitude, height.
Specs position_specs(const MatlabPositions& m) { return {{m.t, "t"}, {m.lat, "lat"}, {m.lon, "lon"}, {m.h, "h"}}; }
Geodetic position_at(const Columns& c, std::size_t i, const MatlabPositions& m) {
  return {c.c[1][i] * m.angle_to_rad, c.c[2][i] * m.angle_to_rad, c.c[3][i] + m.h_offset_m};
}

void import_gnss(const MatlabGnss& m, GpsTimeLine& line, DriveSink& out) {
  Specs specs = position_specs(m);
  const char* sigma_roles[3] = {"sigma_e", "sigma_n", "sigma_u"};
  for (int k = 0; k < 3; ++k)
    if (m.sigma[k]) specs.emplace_back(*m.sigma[k], sigma_roles[k]);
  for_each_row(m.file, specs, line, [&](const Columns& c, std::size_t i, double t) {
    GnssFix f{t, position_at(c, i, m), Vec3::Zero()};
    std::size_t next = 4;
    for (int k = 0; k < 3; ++k) f.sigma_enu[k] = m.sigma[k] ? c.c[next++][i] : (k < 2 ? m.sigma_horizontal_m : m.sigma_up_m);
    out.gnss(f);
  });
}

void import_reference(const MatlabReference& m, GpsTimeLine& line, DriveSink& out) {
  Specs specs = position_specs(m);
  specs.insert(specs.end(), {{m.v[0], "ve"}, {m.v[1], "vn"}, {m.v[2], "vu"}, {m.roll, "roll"}, {m.pitch, "pitch"}, {m.heading, "heading"}});
  for_each_row(m.file, specs, line, [&](const Columns& c, std::size_t i, double t) {
    const double roll = c.c[7][i] * m.angle_to_rad, pitch = c.c[8][i] * m.angle_to_rad, heading = c.c[9][i] * m.angle_to_rad;
    out.truth({t, position_at(c, i, m), Vec3(c.c[4][i], c.c[5][i], c.c[6][i]),
               m.heading_is_azimuth ? euler_from_span(roll, pitch, heading) : Euler{pitch, roll, heading}});
  });
}

void import_odometer(const MatlabOdometer& m, GpsTimeLine& line, DriveSink& out) {
  Specs specs{{m.t, "t"}, {m.speed, "speed"}};
  if (m.valid) specs.emplace_back(*m.valid, "valid");
  for_each_row(m.file, specs, line, [&](const Columns& c, std::size_t i, double t) {
    out.odometer({t, c.c[1][i] * m.speed_to_si, !m.valid || c.c[2][i] != 0.0});
  });
}

}  // namespace

void import_matlab(const MatlabMapping& mapping, GpsTimeLine& time_line, DriveSink& out) {
  import_imu(mapping.imu, time_line, out);
  import_gnss(mapping.gnss, time_line, out);
  if (mapping.reference) import_reference(*mapping.reference, time_line, out);
  if (mapping.odometer) import_odometer(*mapping.odometer, time_line, out);
}

}  // namespace ldvrig::nav
