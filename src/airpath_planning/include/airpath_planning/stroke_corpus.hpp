// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__STROKE_CORPUS_HPP_
#define AIRPATH_PLANNING__STROKE_CORPUS_HPP_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "airpath_planning/planner_core.hpp"
#include "airpath_planning/spline_core.hpp"
#include "airpath_planning/trajectory_core.hpp"

namespace airpath::planning {

/// How the corpus's hand draws and how a 30 fps camera sees it (image px, x right, y down).
/// The model and the source or assumption behind each value are in the package README.
struct HandModel {
  int image_width_px = 640;
  int image_height_px = 480;
  double fps = 30.0;                  ///< camera frame rate: one point every 1 / fps, Hz
  double peak_speed_px_s = 450.0;     ///< speed on the straights of a segment, px/s
  /// Speed at a corner and at the ends of a stroke, as a share of the peak (velocity minima
  /// at corners: the segmented, minimum-jerk-like profile of drawing movements).
  double corner_speed_fraction = 0.1;
  /// Below this radius of curvature the hand slows as v ~ r^(1/3) (the two-thirds power
  /// law), px.
  double power_law_radius_px = 80.0;
  double tremor_rms_px = 0.3;         ///< hand tremor, RMS per axis, px
  double tremor_min_hz = 5.0;         ///< tremor band: each axis sums sines drawn in it, Hz
  double tremor_max_hz = 10.0;
  double noise_px = 0.3;              ///< detector centroid noise, 1 sigma per axis, px
  double hook_length_px = 18.0;       ///< a hook's length, px
  /// A hook's opening: the stroke turns by pi minus this where a hook meets it, rad.
  double hook_opening_rad = 0.45;
  /// The camera faces the user: the image is the mirror image of the glyph as drawn (the
  /// planner's mirror: true undoes it).
  bool mirror = true;
  double margin_px = 24.0;            ///< every point stays this far inside the image, px
  uint64_t seed = 1;                  ///< stroke i draws its tremor and noise from seed and i

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// One corpus stroke as the camera sees it, and what was meant.
struct CorpusStroke {
  std::string name;                 ///< file stem, e.g. "digit_2"
  std::string description;
  std::vector<Vec2> points_px;      ///< seen points, 1 / fps apart (rounded to 0.001 px)
  std::vector<double> t_s;          ///< their times from the first, s (rounded to 1e-6 s)
  std::vector<Vec2> corners_px;     ///< the glyph's corners (noise-free), in stroke order
  bool hook_start = false;          ///< a short sharp reversal before the glyph
  bool hook_end = false;            ///< and after it
  std::vector<Vec2> hooks_px;       ///< where each hook meets the glyph (noise-free)
  /// The glyph as meant: noise-free, without hooks, about 0.5 px apart.
  std::vector<Vec2> ideal_px;
  double ideal_length_px = 0.0;     ///< length of ideal_px
};

/// The names of the corpus's strokes, in corpus order.
const std::vector<std::string>& corpus_names();

/// The stroke 'name' (one of corpus_names()) drawn by 'hand'; a pure function of its
/// arguments. Throws std::invalid_argument for an unknown name, a hand that does not validate,
/// or a glyph that would leave the image.
CorpusStroke make_corpus_stroke(std::string_view name, const HandModel& hand = {});

/// Every corpus stroke, in corpus order.
std::vector<CorpusStroke> make_corpus(const HandModel& hand = {});

/// The text of the stroke's points CSV: comment lines, the header `x_px,y_px,t_s`, one row per
/// point. `airpath spline --in`, the planner's read_points_csv and the synthetic camera's
/// path_file read it.
std::string corpus_csv(const CorpusStroke& stroke);

/// The floor size the benchmarks draw the corpus at: deploy/sim.yaml's planner (fit_size_m).
inline constexpr double kCorpusFitSizeM = 1.5;

/// 'stroke' planned by PlannerCore as the simulated deploy plans it (its defaults, fit to
/// kCorpusFitSizeM, mirrored) within 'limits', anchored at the origin of `map` heading +x.
/// Throws what PlannerCore::plan throws.
Plan plan_corpus_stroke(const CorpusStroke& stroke, const TrajectoryLimits& limits);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__STROKE_CORPUS_HPP_
