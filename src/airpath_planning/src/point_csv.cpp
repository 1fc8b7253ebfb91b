// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/point_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string_view>

namespace airpath::planning {
namespace {

bool names_axis(std::string_view name, char axis) {
  return !name.empty() && (name[0] == axis || name[0] == axis - 'a' + 'A') &&
         (name.size() == 1 || name[1] == '_');
}

}  // namespace

std::string_view trim_csv(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split_csv_line(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    const size_t length = comma == std::string_view::npos ? comma : comma - start;
    fields.push_back(trim_csv(line.substr(start, length)));
    if (comma == std::string_view::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

std::optional<double> parse_csv_number(std::string_view text) {
  if (text.empty()) {
    return std::nullopt;
  }
  // strtod accepts "1e3", "-.5", "nan", "inf"; the whole field must be consumed.
  const std::string copy(text);
  char* end = nullptr;
  const double v = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size()) {
    return std::nullopt;
  }
  return v;
}

PointTable read_points_csv(std::istream& in, const std::string& source) {
  PointTable table;
  std::string line;
  int line_no = 0;
  bool first_row = true;
  size_t x_col = 0;
  size_t y_col = 1;
  const auto fail = [&](const std::string& what) {
    return CsvError(source + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view row = trim_csv(line);
    if (row.empty() || row.front() == '#') {
      continue;
    }
    const std::vector<std::string_view> fields = split_csv_line(row);
    if (first_row) {
      first_row = false;
      bool numeric = fields.size() >= 2;
      for (size_t i = 0; numeric && i < 2; ++i) {
        numeric = parse_csv_number(fields[i]).has_value();
      }
      if (!numeric) {
        std::optional<size_t> xs;
        std::optional<size_t> ys;
        for (size_t i = 0; i < fields.size(); ++i) {
          if (!xs && names_axis(fields[i], 'x')) {
            xs = i;
          } else if (!ys && names_axis(fields[i], 'y')) {
            ys = i;
          }
        }
        if (!xs || !ys) {
          throw fail("expected numbers 'x,y' or a header naming columns x and y, got '" +
                     std::string(row) + "'");
        }
        x_col = *xs;
        y_col = *ys;
        continue;
      }
    }
    const size_t needed = std::max(x_col, y_col) + 1;
    if (fields.size() < needed) {
      throw fail("expected at least " + std::to_string(needed) + " comma-separated fields, got " +
                 std::to_string(fields.size()));
    }
    const std::string_view xt = fields[x_col];
    const std::string_view yt = fields[y_col];
    if (xt.empty() && yt.empty()) {
      ++table.skipped_empty;
      continue;
    }
    const std::optional<double> x = parse_csv_number(xt);
    const std::optional<double> y = parse_csv_number(yt);
    if (!x || !y) {
      throw fail("'" + std::string(!x ? xt : yt) + "' is not a number (column " +
                 (!x ? "x" : "y") + ")");
    }
    if (!std::isfinite(*x) || !std::isfinite(*y)) {
      throw fail("the point (" + std::string(xt) + ", " + std::string(yt) +
                 ") is not finite; every coordinate must be a number");
    }
    table.points.push_back({*x, *y});
    table.lines.push_back(line_no);
  }
  return table;
}

std::string format_double(double value) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), res.ptr);
}

}  // namespace airpath::planning
