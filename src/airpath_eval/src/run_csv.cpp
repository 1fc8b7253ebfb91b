// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_eval/run_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string_view>

#include "airpath_planning/point_csv.hpp"

namespace airpath::eval {
namespace {

using planning::CsvError;
using planning::format_double;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Rows of a CSV file with a header, as doubles in the order of 'columns'. The first
/// 'required' columns must be present and finite; the others may be absent or empty (NaN).
/// Messages name the first 'listed' columns (all by default).
class NamedTable {
 public:
  NamedTable(std::istream& in, std::string source, std::vector<std::string_view> columns,
             size_t required, size_t listed = std::numeric_limits<size_t>::max())
  : in_(in), source_(std::move(source)), columns_(std::move(columns)), required_(required),
    listed_(std::min(listed, columns_.size())) {}

  /// Calls row(values) for each data row; throws CsvError.
  template <class F>
  void read(F&& row) {
    std::string line;
    bool header = true;
    size_t rows = 0;
    std::vector<double> values(columns_.size());
    while (std::getline(in_, line)) {
      ++line_no_;
      const std::string_view text = planning::trim_csv(line);
      if (text.empty() || text.front() == '#') {
        continue;
      }
      const std::vector<std::string_view> fields = planning::split_csv_line(text);
      if (header) {
        read_header(fields, text);
        header = false;
        continue;
      }
      if (fields.size() != field_count_) {
        throw fail("expected " + std::to_string(field_count_) +
                   " comma-separated fields as in the header, got " +
                   std::to_string(fields.size()));
      }
      for (size_t c = 0; c < columns_.size(); ++c) {
        values[c] = index_[c] ? field(fields[*index_[c]], c) : kNaN;
      }
      row(values);
      ++rows;
    }
    if (header) {
      throw fail("no header; expected a first row naming the columns (" + names() + ")");
    }
    if (rows == 0) {
      throw fail("no samples after the header");
    }
  }

  /// The error "SOURCE:LINE: what" at the current line.
  CsvError fail(const std::string& what) const {
    return CsvError(source_ + ":" + std::to_string(std::max(line_no_, 1)) + ": " + what);
  }

 private:
  std::string names() const {
    std::string out;
    for (size_t c = 0; c < listed_; ++c) {
      out += (c > 0 ? "," : "") + std::string(columns_[c]);
    }
    return out + "; " + std::string(columns_[0]) + " and " + std::string(columns_[1]) +
           " required";
  }

  void read_header(const std::vector<std::string_view>& fields, std::string_view text) {
    field_count_ = fields.size();
    index_.assign(columns_.size(), std::nullopt);
    for (size_t i = 0; i < fields.size(); ++i) {
      for (size_t c = 0; c < columns_.size(); ++c) {
        if (fields[i] != columns_[c]) {
          continue;
        }
        if (index_[c]) {
          throw fail("column '" + std::string(columns_[c]) + "' appears twice in the header");
        }
        index_[c] = i;
      }
    }
    for (size_t c = 0; c < required_; ++c) {
      if (!index_[c]) {
        throw fail("the header has no column '" + std::string(columns_[c]) + "' (got '" +
                   std::string(text) + "'; expected " + names() + ")");
      }
    }
  }

  double field(std::string_view text, size_t c) const {
    if (text.empty() && c >= required_) {
      return kNaN;
    }
    const std::optional<double> v = planning::parse_csv_number(text);
    if (!v) {
      throw fail("'" + std::string(text) + "' is not a number (column " +
                 std::string(columns_[c]) + ")");
    }
    if (c < required_ && !std::isfinite(*v)) {
      throw fail(std::string(columns_[c]) + " is '" + std::string(text) +
                 "'; positions must be finite numbers");
    }
    return *v;
  }

  std::istream& in_;
  std::string source_;
  std::vector<std::string_view> columns_;
  size_t required_;
  size_t listed_;
  int line_no_ = 0;
  size_t field_count_ = 0;
  std::vector<std::optional<size_t>> index_;
};

}  // namespace

void write_planned_csv(std::ostream& out, const std::vector<PlannedSample>& samples) {
  // A plan without corners is written exactly as before there were corners.
  const bool corners = std::any_of(samples.begin(), samples.end(),
                                   [](const PlannedSample& p) { return p.corner; });
  out << kPlannedHeader << (corners ? std::string(",") + kCornerColumn : "") << '\n';
  for (const PlannedSample& p : samples) {
    out << format_double(p.s_m) << ',' << format_double(p.t_s) << ',' << format_double(p.x_m)
        << ',' << format_double(p.y_m) << ',' << format_double(p.yaw_rad) << ','
        << format_double(p.kappa_1_m) << ',' << format_double(p.v_m_s);
    if (corners) {
      out << ',' << (p.corner ? '1' : '0');
    }
    out << '\n';
  }
}

void write_actual_csv(std::ostream& out, const std::vector<ActualSample>& samples) {
  out << kActualHeader << '\n';
  for (const ActualSample& a : samples) {
    out << format_double(a.t_s) << ',' << format_double(a.x_m) << ',' << format_double(a.y_m)
        << ',' << format_double(a.yaw_rad) << '\n';
  }
}

std::vector<PlannedSample> read_planned_csv(std::istream& in, const std::string& source) {
  std::vector<PlannedSample> out;
  bool chord_s = false;
  // The corner flag (last) is a run folder's detail: not named in the messages about the header.
  const std::vector<std::string_view> columns{"x_m",     "y_m",       "s_m",   "t_s",
                                              "yaw_rad", "kappa_1_m", "v_m_s", kCornerColumn};
  NamedTable table(in, source, columns, 2, columns.size() - 1);
  table.read([&](const std::vector<double>& v) {
    if (!std::isnan(v[7]) && v[7] != 0.0 && v[7] != 1.0) {
      throw table.fail(std::string(kCornerColumn) + " is '" + format_double(v[7]) +
                       "'; expected 0, 1 or empty");
    }
    PlannedSample p{v[2], v[3], v[0], v[1], v[4], v[5], v[6], v[7] == 1.0};
    if (out.empty()) {
      chord_s = std::isnan(p.s_m);
    }
    if (chord_s) {
      // No s_m column (or an empty one): the arc length along the samples.
      p.s_m = out.empty() ? 0.0
                          : out.back().s_m + std::hypot(p.x_m - out.back().x_m,
                                                        p.y_m - out.back().y_m);
    }
    out.push_back(p);
  });
  return out;
}

std::vector<ActualSample> read_actual_csv(std::istream& in, const std::string& source) {
  std::vector<ActualSample> out;
  NamedTable(in, source, {"x_m", "y_m", "t_s", "yaw_rad"}, 2)
    .read([&](const std::vector<double>& v) { out.push_back({v[2], v[0], v[1], v[3], 0}); });
  return out;
}

}  // namespace airpath::eval
