// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__POINT_CSV_HPP_
#define AIRPATH_PLANNING__POINT_CSV_HPP_

#include <istream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "airpath_planning/spline_core.hpp"

namespace airpath::planning {

/// A malformed points file; what() is "SOURCE:LINE: problem".
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Points read from a CSV file.
struct PointTable {
  std::vector<Vec2> points;
  std::vector<int> lines;    ///< 1-based line of each point
  size_t skipped_empty = 0;  ///< rows whose x and y were both empty (e.g. "no blob" frames)
};

/// Reads `x,y` rows. An optional first row of names picks the columns named `x` and `y` (or
/// `x_<unit>`, `y_<unit>`, as `airpath detect` writes them); without one, the first two columns
/// are used. Blank lines and lines starting with '#' are ignored, rows with both fields empty
/// are skipped and counted. Throws CsvError ("SOURCE:LINE: ...") for a field that is not a
/// finite number, a missing column or a header without x and y.
PointTable read_points_csv(std::istream& in, const std::string& source);

/// Shortest decimal text that reads back to exactly 'value'.
std::string format_double(double value);

/// 's' without leading and trailing spaces, tabs and '\r'.
std::string_view trim_csv(std::string_view s);

/// The comma-separated fields of 'line', each trimmed of spaces, tabs and '\r' (views into it).
std::vector<std::string_view> split_csv_line(std::string_view line);

/// 'text' as a number if all of it is one (strtod's syntax: "1e3", "-.5", "nan", "inf").
std::optional<double> parse_csv_number(std::string_view text);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__POINT_CSV_HPP_
