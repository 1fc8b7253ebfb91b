// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "airpath_eval/run_csv.hpp"
#include "airpath_planning/point_csv.hpp"

using airpath::eval::read_actual_csv;
using airpath::eval::read_planned_csv;
using airpath::planning::CsvError;

namespace {

std::string planned_error(const std::string& text) {
  std::istringstream in(text);
  try {
    (void)read_planned_csv(in, "P.csv");
  } catch (const CsvError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string actual_error(const std::string& text) {
  std::istringstream in(text);
  try {
    (void)read_actual_csv(in, "A.csv");
  } catch (const CsvError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

// Columns are found by name in any order; unknown columns are ignored, absent ones are NaN.
TEST(ReadPlannedCsv, finds_columns_by_name_in_any_order) {
  std::istringstream in("# planned by hand\n\nv_m_s,y_m,note,x_m,t_s\n0.2,1,a,2,0.5\n"
                        "0.3, 1.5 ,b,2,1\n");
  const auto p = read_planned_csv(in, "P.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].x_m, 2.0);
  EXPECT_EQ(p[0].y_m, 1.0);
  EXPECT_EQ(p[1].y_m, 1.5);
  EXPECT_EQ(p[1].v_m_s, 0.3);
  EXPECT_EQ(p[1].t_s, 1.0);
  EXPECT_TRUE(std::isnan(p[0].yaw_rad));
  EXPECT_TRUE(std::isnan(p[0].kappa_1_m));
  // No s_m column: the arc length along the samples, 0 then 0.5 m.
  EXPECT_EQ(p[0].s_m, 0.0);
  EXPECT_DOUBLE_EQ(p[1].s_m, 0.5);
}

TEST(ReadActualCsv, reads_x_and_y_and_leaves_missing_times_unknown) {
  std::istringstream in("x_m,y_m\n1,2\n3,4\n");
  const auto a = read_actual_csv(in, "A.csv");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].x_m, 3.0);
  EXPECT_EQ(a[1].y_m, 4.0);
  EXPECT_TRUE(std::isnan(a[0].t_s));
  EXPECT_TRUE(std::isnan(a[0].yaw_rad));
}

// Optional fields may be empty or "nan" (as NaN is written); positions may not.
TEST(ReadActualCsv, accepts_empty_optional_fields_but_not_missing_positions) {
  std::istringstream in("t_s,x_m,y_m,yaw_rad\n,1,2,nan\n");
  const auto a = read_actual_csv(in, "A.csv");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_TRUE(std::isnan(a[0].t_s));
  EXPECT_TRUE(std::isnan(a[0].yaw_rad));
  EXPECT_EQ(actual_error("t_s,x_m,y_m\n0,,2\n"), "A.csv:2: '' is not a number (column x_m)");
}

// Every problem is "FILE:LINE: problem", with the line of the offending row.
TEST(ReadPlannedCsv, reports_bad_input_with_file_and_line) {
  EXPECT_EQ(planned_error(""),
            "P.csv:1: no header; expected a first row naming the columns "
            "(x_m,y_m,s_m,t_s,yaw_rad,kappa_1_m,v_m_s; x_m and y_m required)");
  EXPECT_EQ(planned_error("# only a comment\n"),
            "P.csv:1: no header; expected a first row naming the columns "
            "(x_m,y_m,s_m,t_s,yaw_rad,kappa_1_m,v_m_s; x_m and y_m required)");
  EXPECT_EQ(planned_error("x,y\n0,0\n"),
            "P.csv:1: the header has no column 'x_m' (got 'x,y'; expected "
            "x_m,y_m,s_m,t_s,yaw_rad,kappa_1_m,v_m_s; x_m and y_m required)");
  EXPECT_EQ(planned_error("x_m,y_m\n"), "P.csv:1: no samples after the header");
  EXPECT_EQ(planned_error("x_m,y_m\n0,0\n\n1,2,3\n"),
            "P.csv:4: expected 2 comma-separated fields as in the header, got 3");
  EXPECT_EQ(planned_error("x_m,y_m,v_m_s\n0,0,0\n1,abc,0\n"),
            "P.csv:3: 'abc' is not a number (column y_m)");
  EXPECT_EQ(planned_error("x_m,y_m,v_m_s\n0,0,fast\n"),
            "P.csv:2: 'fast' is not a number (column v_m_s)");
  EXPECT_EQ(planned_error("x_m,y_m\ninf,0\n"),
            "P.csv:2: x_m is 'inf'; positions must be finite numbers");
  EXPECT_EQ(planned_error("x_m,y_m,x_m\n0,0,0\n"),
            "P.csv:1: column 'x_m' appears twice in the header");
  EXPECT_EQ(actual_error("t_s,x_m\n0,1\n"),
            "A.csv:1: the header has no column 'y_m' (got 't_s,x_m'; expected "
            "x_m,y_m,t_s,yaw_rad; x_m and y_m required)");
}

// Written samples read back bit for bit (shortest round-trip text).
TEST(WriteCsv, round_trips_doubles_exactly) {
  const std::vector<airpath::eval::PlannedSample> planned{
    {0.0, 0.0, 1.0 / 3.0, -2.0 / 7.0, 0.1, 1e-17, 0.7}, {0.1 + 0.2, 1e300, 5e-324, 3.0, -0.0,
                                                        4.0, 0.0}};
  std::stringstream p;
  airpath::eval::write_planned_csv(p, planned);
  EXPECT_EQ(p.str().substr(0, p.str().find('\n')), "s_m,t_s,x_m,y_m,yaw_rad,kappa_1_m,v_m_s");
  const auto back = read_planned_csv(p, "mem");
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].s_m, planned[i].s_m);
    EXPECT_EQ(back[i].t_s, planned[i].t_s);
    EXPECT_EQ(back[i].x_m, planned[i].x_m);
    EXPECT_EQ(back[i].y_m, planned[i].y_m);
    EXPECT_EQ(back[i].yaw_rad, planned[i].yaw_rad);
    EXPECT_EQ(back[i].kappa_1_m, planned[i].kappa_1_m);
    EXPECT_EQ(back[i].v_m_s, planned[i].v_m_s);
  }
  const std::vector<airpath::eval::ActualSample> actual{{0.02, 0.1 + 0.2, 1.0 / 3.0, 2.5, 4}};
  std::stringstream a;
  airpath::eval::write_actual_csv(a, actual);
  EXPECT_EQ(a.str(), "t_s,x_m,y_m,yaw_rad\n0.02,0.30000000000000004,0.3333333333333333,2.5\n");
  const auto actual_back = read_actual_csv(a, "mem");
  ASSERT_EQ(actual_back.size(), 1u);
  EXPECT_EQ(actual_back[0].x_m, 0.1 + 0.2);
  EXPECT_EQ(actual_back[0].y_m, 1.0 / 3.0);
}

// The optional 'corner' column marks the corners: 1 is one, 0 or empty is not; any other value
// is an error with its line. It is not named in the messages about the header.
TEST(ReadPlannedCsv, reads_the_corner_flags) {
  std::istringstream in("x_m,y_m,corner\n0,0,0\n1,0,1\n1,0,\n1,1,0\n");
  const auto p = read_planned_csv(in, "P.csv");
  ASSERT_EQ(p.size(), 4u);
  EXPECT_FALSE(p[0].corner);
  EXPECT_TRUE(p[1].corner);
  EXPECT_FALSE(p[2].corner);
  EXPECT_FALSE(p[3].corner);
  std::istringstream plain("x_m,y_m\n0,0\n1,0\n");
  for (const auto& sample : read_planned_csv(plain, "P.csv")) {
    EXPECT_FALSE(sample.corner);
  }
  EXPECT_EQ(planned_error("x_m,y_m,corner\n0,0,0\n1,0,2\n"),
            "P.csv:3: corner is '2'; expected 0, 1 or empty");
  EXPECT_EQ(planned_error("x_m,y_m,corner\n0,0,yes\n"),
            "P.csv:2: 'yes' is not a number (column corner)");
}

// With a corner, planned.csv gets the column 'corner' last, 1 at the corner; without, it is
// written as it always was (WriteCsv.round_trips_doubles_exactly).
TEST(WriteCsv, writes_the_corner_column_only_for_a_plan_with_corners) {
  std::vector<airpath::eval::PlannedSample> planned{{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
                                                    {1.0, 5.0, 1.0, 0.0, 0.0, 0.0, 0.0, true},
                                                    {1.0, 6.0, 1.0, 0.0, 1.5, 0.0, 0.0}};
  std::stringstream p;
  airpath::eval::write_planned_csv(p, planned);
  EXPECT_EQ(p.str(), "s_m,t_s,x_m,y_m,yaw_rad,kappa_1_m,v_m_s,corner\n0,0,0,0,0,0,0,0\n"
                     "1,5,1,0,0,0,0,1\n1,6,1,0,1.5,0,0,0\n");
  const auto back = read_planned_csv(p, "mem");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_FALSE(back[0].corner);
  EXPECT_TRUE(back[1].corner);
  EXPECT_EQ(back[2].yaw_rad, 1.5);
}
