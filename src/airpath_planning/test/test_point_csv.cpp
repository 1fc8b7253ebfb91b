// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "airpath_planning/point_csv.hpp"

using airpath::planning::CsvError;
using airpath::planning::PointTable;
using airpath::planning::Vec2;

namespace {

PointTable read(const std::string& text) {
  std::istringstream in(text);
  return airpath::planning::read_points_csv(in, "pts.csv");
}

std::string error_of(const std::string& text) {
  try {
    (void)read(text);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(PointCsv, reads_rows_without_a_header) {
  const PointTable t = read("1,2\n 3.5 , -4e-1\n\n# comment\n5,6\n");
  ASSERT_EQ(t.points.size(), 3u);
  EXPECT_EQ(t.points[1], (Vec2{3.5, -0.4}));
  EXPECT_EQ(t.lines[2], 5);
}

TEST(PointCsv, header_picks_the_x_and_y_columns) {
  const PointTable plain = read("x,y\n1,2\n");
  EXPECT_EQ(plain.points.at(0), (Vec2{1, 2}));
  // What `airpath detect` writes; empty x/y (no blob in that frame) are skipped and counted.
  const PointTable detect =
    read("frame,t_s,x_px,y_px,area_px\n0,0.0,10.5,20.25,300\n1,0.033,,,\n2,0.066,11,21,280\n");
  ASSERT_EQ(detect.points.size(), 2u);
  EXPECT_EQ(detect.points[0], (Vec2{10.5, 20.25}));
  EXPECT_EQ(detect.points[1], (Vec2{11, 21}));
  EXPECT_EQ(detect.skipped_empty, 1u);
  EXPECT_EQ(read("Y_m,X_m\r\n1,2\r\n").points.at(0), (Vec2{2, 1}));
}

TEST(PointCsv, errors_name_the_file_and_line) {
  EXPECT_EQ(error_of("x,y\n1,2\n3,abc\n"), "pts.csv:3: 'abc' is not a number (column y)");
  EXPECT_EQ(error_of("1,2\n7\n"), "pts.csv:2: expected at least 2 comma-separated fields, got 1");
  EXPECT_EQ(error_of("a,b\n1,2\n"),
            "pts.csv:1: expected numbers 'x,y' or a header naming columns x and y, got 'a,b'");
  EXPECT_EQ(error_of("1,2\nnan,3\n"),
            "pts.csv:2: the point (nan, 3) is not finite; every coordinate must be a number");
  EXPECT_EQ(error_of("1,2\n1,inf\n").substr(0, 10), "pts.csv:2:");
  EXPECT_EQ(error_of("1,2\n1,\n"), "pts.csv:2: '' is not a number (column y)");
}

TEST(PointCsv, format_double_round_trips_exactly) {
  for (double v : {0.1, 1.0 / 3.0, -1e-300, 12345.678, std::numeric_limits<double>::max()}) {
    EXPECT_EQ(std::stod(airpath::planning::format_double(v)), v);
  }
  EXPECT_EQ(airpath::planning::format_double(0.5), "0.5");
}
