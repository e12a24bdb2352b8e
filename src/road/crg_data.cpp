#include "semiactive/road/crg_data.hpp"

#include <cmath>

namespace semiactive::road {

const char* to_string(CrgFormat format) {
  switch (format) {
    case CrgFormat::lrfi:
      return "LRFI";
    case CrgFormat::ldfi:
      return "LDFI";
    case CrgFormat::krbi:
      return "KRBI";
    case CrgFormat::kdbi:
      return "KDBI";
  }
  return "?";
}

namespace {

CrgProblem whole(std::string reason) {
  CrgProblem p;
  p.reason = std::move(reason);
  return p;
}

CrgProblem at(std::size_t row, CrgProblem::Column column, std::size_t long_section, std::string reason) {
  return CrgProblem{row, column, long_section, std::move(reason)};
}

/// A reference-line channel of nu values, finite from `first` on.
std::optional<CrgProblem> check_channel(const std::vector<double>& values, std::size_t rows,
                                        std::size_t first, CrgProblem::Column column, const char* name) {
  if (values.empty()) return std::nullopt;
  if (values.size() != rows)
    return whole(std::string(name) + " has " + std::to_string(values.size()) + " values, the grid " +
                 std::to_string(rows) + " cross sections");
  for (std::size_t i = first; i < rows; ++i)
    if (!std::isfinite(values[i])) return at(i, column, 0, std::string(name) + " is not finite");
  return std::nullopt;
}

}  // namespace

std::optional<CrgProblem> find_problem(const CrgData& d) {
  if (!std::isfinite(d.u_start)) return whole("REFERENCE_LINE_START_U is not finite");
  if (!(std::isfinite(d.u_increment) && d.u_increment > 0.0))
    return whole("REFERENCE_LINE_INCREMENT must be finite and > 0 (got " + std::to_string(d.u_increment) +
                 ")");
  if (!std::isfinite(d.start_z)) return whole("REFERENCE_LINE_START_Z is not finite");
  if (d.v.size() < 2) return whole("needs at least two long sections, got " + std::to_string(d.v.size()));
  for (std::size_t j = 0; j < d.v.size(); ++j) {
    if (!std::isfinite(d.v[j])) return whole("long section " + std::to_string(j + 1) + ": v is not finite");
    if (j > 0 && !(d.v[j] > d.v[j - 1]))
      return whole("long sections must lie at strictly increasing v (" + std::to_string(d.v[j]) + " after " +
                   std::to_string(d.v[j - 1]) + ")");
  }
  if (d.z.size() % d.v.size() != 0)
    return whole(std::to_string(d.z.size()) + " heights do not fill rows of " + std::to_string(d.v.size()) +
                 " long sections");
  const std::size_t rows = d.rows();
  if (rows < 2) return whole("needs at least two cross sections, got " + std::to_string(rows));
  if (!std::isfinite(d.u_end())) return whole("the reference line's end u is not finite");
  // Every cross section at its own u: the increment must not vanish in the rounding of u_start (a file
  // written from these data could not be read back).
  const double sections = (d.u_end() - d.u_start) / d.u_increment;
  if (!(std::fabs(sections - static_cast<double>(rows - 1)) <= 1e-6 * static_cast<double>(rows - 1)))
    return whole("REFERENCE_LINE_INCREMENT = " + std::to_string(d.u_increment) +
                 " m is below the resolution of u at REFERENCE_LINE_START_U = " + std::to_string(d.u_start) +
                 " m: the cross sections' u cannot be told apart");
  if (auto p = check_channel(d.heading, rows, 1, CrgProblem::Column::heading, "the heading")) return p;
  if (auto p = check_channel(d.slope, rows, 1, CrgProblem::Column::slope, "the slope")) return p;
  if (auto p = check_channel(d.banking, rows, 0, CrgProblem::Column::banking, "the banking")) return p;
  const bool filled = d.modifiers.nan_mode && *d.modifiers.nan_mode != CrgNanMode::keep;
  const std::size_t nv = d.v.size();
  for (std::size_t i = 0; i < rows; ++i) {
    std::size_t first = nv, last = 0;
    for (std::size_t j = 0; j < nv; ++j) {
      const double z = d.at(i, j);
      if (std::isinf(z)) return at(i, CrgProblem::Column::height, j, "height is infinite");
      if (!std::isnan(z)) {
        if (first == nv) first = j;
        last = j;
      }
    }
    if (first == nv)
      return at(i, CrgProblem::Column::height, 0, "cross section has no valid height (all NaN)");
    for (std::size_t j = first; j <= last; ++j)
      if (std::isnan(d.at(i, j)))
        return at(
            i, CrgProblem::Column::height, j,
            "height is NaN between valid heights (the format allows NaN only from the borders inwards)");
    if (!filled && (first > 0 || last + 1 < nv))
      return at(i, CrgProblem::Column::height, first > 0 ? 0 : last + 1,
                "height is NaN and the file does not fill it (GRID_NAN_MODE = 1 or 2 in $ROAD_CRG_MODS)");
  }
  const CrgOptions& o = d.options;
  if (!(std::isfinite(o.smooth_begin_m) && o.smooth_begin_m >= 0.0 && std::isfinite(o.smooth_end_m) &&
        o.smooth_end_m >= 0.0))
    return whole("BORDER_SMOOTH_UBEG and BORDER_SMOOTH_UEND must be finite and >= 0");
  if (!std::isfinite(o.border_offset_v)) return whole("BORDER_OFFSET_V is not finite");
  const CrgModifiers& m = d.modifiers;
  for (const double value : {m.nan_offset, m.scale_z_grid, m.scale_slope, m.scale_banking, m.offset_z})
    if (!std::isfinite(value)) return whole("a modifier ($ROAD_CRG_MODS) is not finite");
  return std::nullopt;
}

}  // namespace semiactive::road
