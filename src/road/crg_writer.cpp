#include "semiactive/road/crg_writer.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "semiactive/files/output_file.hpp"
#include "semiactive/road/crg_reader.hpp"

namespace semiactive::road {
namespace {

std::string exact(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

/// The most significant digits (17 at most) of `value` that fit in `width` characters, or 0.
int digits_that_fit(double value, std::size_t width) {
  char text[40];
  for (int digits = 17; digits >= 1; --digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strlen(text) <= width) return digits;
  }
  return 0;
}

/// `value` right-aligned in `width` characters with as many digits as fit; with a blank before it when that
/// leaves at least 7 (LRFI) or 15 (LDFI) digits, else the field fills its width (fields may touch: the
/// reader cuts them by width).
std::string field(double value, std::size_t width) {
  if (std::isnan(value)) return std::string(width - 9, ' ') + "*missing*";
  int digits = digits_that_fit(value, width - 1);
  if (digits < (width >= 20 ? 15 : 7)) digits = digits_that_fit(value, width);
  if (digits == 0)
    throw std::invalid_argument("crg writer: " + exact(value) + " does not fit " + std::to_string(width) +
                                " characters");
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return std::string(width - std::strlen(text), ' ') + text;
}

void put_big_endian(std::ostream& out, double value, std::size_t width) {
  std::uint64_t bits = 0;
  if (width == 4) {
    const float f = static_cast<float>(value);
    std::uint32_t b = 0;
    std::memcpy(&b, &f, 4);
    bits = b;
  } else {
    std::memcpy(&bits, &value, 8);
  }
  char bytes[8];
  for (std::size_t k = 0; k < width; ++k)
    bytes[k] = static_cast<char>((bits >> (8 * (width - 1 - k))) & 0xFF);
  out.write(bytes, static_cast<std::streamsize>(width));
}

}  // namespace

void write_crg(const CrgData& d, CrgFormat format, std::ostream& out) {
  if (const auto problem = find_problem(d))
    throw std::invalid_argument("crg writer: cross section " + std::to_string(problem->row + 1) + ": " +
                                problem->reason);
  const std::size_t nu = d.rows(), nv = d.v.size();
  out << "$CT\n";
  std::istringstream comment(d.comment);
  for (std::string line; std::getline(comment, line);) {
    // A comment line must not open or close a section.
    out << (!line.empty() && line.front() == '$' ? " " : "") << line.substr(0, 71) << '\n';
  }
  out << "$\n$ROAD_CRG\n";
  out << "REFERENCE_LINE_START_U = " << exact(d.u_start) << '\n';
  out << "REFERENCE_LINE_END_U = " << exact(d.u_end()) << '\n';
  out << "REFERENCE_LINE_INCREMENT = " << exact(d.u_increment) << '\n';
  out << "LONG_SECTION_V_RIGHT = " << exact(d.v.front()) << '\n';
  out << "LONG_SECTION_V_LEFT = " << exact(d.v.back()) << '\n';
  out << "REFERENCE_LINE_START_X = " << exact(d.start_x) << '\n';
  out << "REFERENCE_LINE_START_Y = " << exact(d.start_y) << '\n';
  out << "REFERENCE_LINE_START_PHI = " << exact(d.start_phi) << '\n';
  out << "REFERENCE_LINE_START_Z = " << exact(d.start_z) << '\n';
  out << "$\n$KD_DEFINITION\n#:" << to_string(format) << '\n';
  std::vector<const std::vector<double>*> columns;
  if (!d.heading.empty()) out << "D:reference line phi,rad\n", columns.push_back(&d.heading);
  if (!d.banking.empty()) out << "D:reference line banking,m/m\n", columns.push_back(&d.banking);
  if (!d.slope.empty()) out << "D:reference line slope,m/m\n", columns.push_back(&d.slope);
  for (const double v : d.v) out << "D:long section at v = " << exact(v) << ",m\n";
  out << "$\n";
  const CrgOptions& o = d.options;
  if (o.border_mode_v || o.border_offset_v != 0.0 || o.smooth_begin_m > 0.0 || o.smooth_end_m > 0.0) {
    out << "$ROAD_CRG_OPTS\n";
    if (o.border_mode_v) out << "BORDER_MODE_V = " << static_cast<int>(*o.border_mode_v) << '\n';
    if (o.border_offset_v != 0.0) out << "BORDER_OFFSET_V = " << exact(o.border_offset_v) << '\n';
    if (o.smooth_begin_m > 0.0) out << "BORDER_SMOOTH_UBEG = " << exact(o.smooth_begin_m) << '\n';
    if (o.smooth_end_m > 0.0) out << "BORDER_SMOOTH_UEND = " << exact(o.smooth_end_m) << '\n';
    out << "$\n";
  }
  const CrgModifiers& m = d.modifiers;
  if (m.nan_mode || m.nan_offset != 0.0 || m.scale_z_grid != 0.0 || m.scale_slope != 0.0 ||
      m.scale_banking != 0.0 || m.offset_z != 0.0) {
    out << "$ROAD_CRG_MODS\n";
    if (m.nan_mode) out << "GRID_NAN_MODE = " << static_cast<int>(*m.nan_mode) << '\n';
    if (m.nan_offset != 0.0) out << "GRID_NAN_OFFSET = " << exact(m.nan_offset) << '\n';
    if (m.scale_z_grid != 0.0) out << "SCALE_Z_GRID = " << exact(m.scale_z_grid) << '\n';
    if (m.scale_slope != 0.0) out << "SCALE_SLOPE = " << exact(m.scale_slope) << '\n';
    if (m.scale_banking != 0.0) out << "SCALE_BANKING = " << exact(m.scale_banking) << '\n';
    if (m.offset_z != 0.0) out << "REFLINE_OFFSET_Z = " << exact(m.offset_z) << '\n';
    out << "$\n";
  }
  out << "$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$\n";
  const auto value = [&](std::size_t i, std::size_t c) {
    return c < columns.size() ? (*columns[c])[i] : d.at(i, c - columns.size());
  };
  const std::size_t nch = columns.size() + nv;
  if (format == CrgFormat::lrfi || format == CrgFormat::ldfi) {
    const std::size_t width = format == CrgFormat::lrfi ? 10 : 20, per_record = 80 / width;
    for (std::size_t i = 0; i < nu; ++i)
      for (std::size_t c = 0; c < nch; ++c) {
        out << field(value(i, c), width);
        if ((c + 1) % per_record == 0 || c + 1 == nch) out << '\n';
      }
  } else {
    const std::size_t width = format == CrgFormat::krbi ? 4 : 8;
    for (std::size_t i = 0; i < nu; ++i)
      for (std::size_t c = 0; c < nch; ++c) put_big_endian(out, value(i, c), width);
    const std::size_t bytes = nu * nch * width;
    for (std::size_t k = bytes; k % 80 != 0; k += width) put_big_endian(out, std::nan(""), width);
  }
  if (!out) throw std::runtime_error("crg writer: writing failed");
}

void write_crg_file(const CrgData& data, CrgFormat format, const std::filesystem::path& path) {
  std::ostringstream out(std::ios::binary);
  write_crg(data, format, out);
  files::write_file_atomically(path, out.str());
}

CrgData crg_from_profile(const RoadProfile& profile, const CrgSampling& s) {
  const auto check = [](bool ok, const char* field, double value) {
    if (!ok)
      throw std::invalid_argument(std::string("crg sampling: ") + field + " out of range (got " +
                                  exact(value) + ")");
  };
  check(std::isfinite(s.start_m), "start_m", s.start_m);
  check(std::isfinite(s.end_m) && s.end_m > s.start_m, "end_m (> start_m)", s.end_m);
  check(std::isfinite(s.spacing_m) && s.spacing_m > 0.0, "spacing_m (> 0)", s.spacing_m);
  check(std::isfinite(s.half_track_m) && s.half_track_m > 0.0, "half_track_m (> 0)", s.half_track_m);
  check(std::isfinite(s.half_width_m) && s.half_width_m > s.half_track_m, "half_width_m (> half_track_m)",
        s.half_width_m);
  const double intervals = std::floor((s.end_m - s.start_m) / s.spacing_m + 1e-9);
  check(intervals >= 1.0 && (intervals + 1.0) * 4.0 <= static_cast<double>(kMaxCrgValues),
        "(end_m - start_m) / spacing_m (1 to 1e7 cross sections)", intervals);
  const auto nu = static_cast<std::size_t>(intervals) + 1;
  CrgData d;
  d.comment = "Road profile sampled by semiactive (crg_from_profile): tracks at v = +-" +
              exact(s.half_track_m) + " m";
  d.u_start = s.start_m;
  d.u_increment = s.spacing_m;
  d.v = {-s.half_width_m, -s.half_track_m, s.half_track_m, s.half_width_m};
  d.z.resize(nu * 4);
  for (std::size_t i = 0; i < nu; ++i) {
    const double x = s.start_m + s.spacing_m * static_cast<double>(i);
    const double right = profile.height_at(Track::right, x, -s.half_track_m);
    const double left = profile.height_at(Track::left, x, s.half_track_m);
    d.z[4 * i] = d.z[4 * i + 1] = right;
    d.z[4 * i + 2] = d.z[4 * i + 3] = left;
  }
  return d;
}

}  // namespace semiactive::road
