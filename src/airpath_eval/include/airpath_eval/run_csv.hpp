// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_EVAL__RUN_CSV_HPP_
#define AIRPATH_EVAL__RUN_CSV_HPP_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "airpath_eval/evaluator_core.hpp"

namespace airpath::eval {

/// Header of planned.csv.
inline constexpr const char* kPlannedHeader = "s_m,t_s,x_m,y_m,yaw_rad,kappa_1_m,v_m_s";
/// The column planned.csv has after kPlannedHeader's when the plan has corners: 1 at a corner
/// (PlannedSample::corner), else 0.
inline constexpr const char* kCornerColumn = "corner";
/// Header of actual.csv.
inline constexpr const char* kActualHeader = "t_s,x_m,y_m,yaw_rad";

/// Writes 'samples' under kPlannedHeader, doubles in shortest round-trip form; when any sample
/// is a corner, with the kCornerColumn column last.
void write_planned_csv(std::ostream& out, const std::vector<PlannedSample>& samples);
/// Writes 'samples' under kActualHeader, doubles in shortest round-trip form.
void write_actual_csv(std::ostream& out, const std::vector<ActualSample>& samples);

/// Reads planned samples. The first row (after blank and '#' lines) names the columns; x_m and
/// y_m are required, the other columns of kPlannedHeader are optional, in any order, and other
/// names are ignored. A missing s_m is the cumulative chord length; other missing or empty
/// optional fields read as NaN. An optional kCornerColumn column marks the corners (1; 0 or
/// empty: none). Throws planning::CsvError ("SOURCE:LINE: problem") for a
/// missing header or column, a wrong field count, a field that is not a number, a non-finite
/// x_m/y_m, a corner flag other than 0 or 1, or no samples.
std::vector<PlannedSample> read_planned_csv(std::istream& in, const std::string& source);

/// Reads actual samples like read_planned_csv() (x_m, y_m required; t_s and yaw_rad optional).
std::vector<ActualSample> read_actual_csv(std::istream& in, const std::string& source);

}  // namespace airpath::eval

#endif  // AIRPATH_EVAL__RUN_CSV_HPP_
