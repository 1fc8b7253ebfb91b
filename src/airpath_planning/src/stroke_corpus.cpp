// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/stroke_corpus.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>

namespace airpath::planning {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kStepPx = 0.5;  // geometry sampling step: far below the 1/30 s frame spacing
constexpr int kTremorSines = 3;  // sines per axis: a band, not one pure tone

Vec2 direction(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }

/// A corner-free stretch of a stroke, sampled about kStepPx apart, and its speed factor.
struct Piece {
  std::vector<Vec2> points;
  double speed = 1.0;  ///< times HandModel::peak_speed_px_s
};

/// Turtle geometry in image axes (x right, y down): heading 0 is +x and a positive turn is
/// clockwise on screen. Smooth moves extend the current piece; corner() starts a new one.
class Turtle {
 public:
  Turtle(Vec2 start, double heading_deg) : heading_(heading_deg * kDeg) {
    pieces_.push_back({{start}, 1.0});
  }

  Turtle& speed(double factor) {
    pieces_.back().speed = factor;
    return *this;
  }
  Turtle& forward(double length_px) {
    const int n = std::max(1, static_cast<int>(std::ceil(length_px / kStepPx)));
    const Vec2 a = here();
    for (int i = 1; i <= n; ++i) {
      add(a + (length_px * i / n) * direction(heading_));
    }
    return *this;
  }
  /// Turns by 'turn_deg' while moving, the radius going linearly from 'r0_px' to 'r1_px'.
  Turtle& spiral(double r0_px, double r1_px, double turn_deg) {
    const double turn = turn_deg * kDeg;
    const double length = 0.5 * (r0_px + r1_px) * std::abs(turn);
    // Integrates the heading along the arc length with the midpoint rule on a fine grid.
    const int n = std::max(4, static_cast<int>(std::ceil(length / kStepPx)) * 8);
    const double ds = length / n;
    Vec2 p = here();
    const double h0 = heading_;
    double h = h0;
    for (int i = 0; i < n; ++i) {
      // The radius is linear in the turned angle; dh/ds = 1 / r.
      const double r = r0_px + (r1_px - r0_px) * std::abs(h - h0) / std::abs(turn);
      const double hm = h + std::copysign(0.5 * ds / r, turn);
      p = p + ds * direction(hm);
      h += std::copysign(ds / r, turn);
      if ((i + 1) % 8 == 0 || i + 1 == n) {
        add(p);
      }
    }
    heading_ = h0 + turn;
    return *this;
  }
  Turtle& arc(double radius_px, double turn_deg) { return spiral(radius_px, radius_px, turn_deg); }
  /// A sharp turn in place: the stroke's next piece.
  Turtle& corner(double turn_deg) {
    heading_ += turn_deg * kDeg;
    pieces_.push_back({{here()}, 1.0});
    return *this;
  }

  std::vector<Piece> pieces() && { return std::move(pieces_); }

 private:
  Vec2 here() const { return pieces_.back().points.back(); }
  void add(Vec2 p) { pieces_.back().points.push_back(p); }

  double heading_;
  std::vector<Piece> pieces_;
};

struct Design {
  const char* name;
  const char* description;
  bool hook_start;
  bool hook_end;
  std::function<std::vector<Piece>()> draw;  ///< the glyph as the user sees it (px, y down)
};

/// A loop of cursive writing: a full left turn, tight over the top, wide at the bottom.
void loop(Turtle& t, double wide_px, double tight_px) {
  t.spiral(wide_px, tight_px, -120).arc(tight_px, -120).spiral(tight_px, wide_px, -120);
}

const std::vector<Design>& designs() {
  static const std::vector<Design> d{
    {"digit_2", "a 2: a round top, a diagonal down to one corner, the base to the right; a "
                "hook at the start", true, false, [] {
       Turtle t({0, 0}, -80);
       t.arc(85, 215).forward(240).corner(-135).forward(200);
       return std::move(t).pieces();
     }},
    {"digit_3", "a 3: two bowls meeting at a cusp (one corner); hooks at both ends", true,
     true, [] {
       Turtle t({0, 0}, -60);
       t.arc(72, 230).corner(-160).arc(82, 215);
       return std::move(t).pieces();
     }},
    {"digit_7", "a 7: the bar, one corner, a slightly bent stem; a hook at the end", false,
     true, [] {
       Turtle t({0, 0}, 0);
       t.forward(200).corner(115).forward(120).arc(700, -14).forward(30);
       return std::move(t).pieces();
     }},
    {"letter_L", "an L: down, one right-angle corner, right", false, false, [] {
       Turtle t({0, 0}, 90);
       t.forward(290).corner(-90).forward(180);
       return std::move(t).pieces();
     }},
    {"letter_M", "an M: up, down to the middle, up, down: three corners; a hook at the start",
     true, false, [] {
       Turtle t({0, 0}, -85);
       t.forward(280).corner(150).forward(210).corner(-130).forward(210).corner(150).forward(
         280);
       return std::move(t).pieces();
     }},
    {"letter_S", "an S: two opposite bowls, no corner, an inflection; a hook at the end",
     false, true, [] {
       Turtle t({0, 0}, -160);
       t.arc(75, -180).forward(30).arc(82, 195);
       return std::move(t).pieces();
     }},
    {"spiral", "a spiral from the centre out, 2.5 turns, the radius 30 to 150 px: curvature "
               "falling all along, no corner", false, false, [] {
       Turtle t({0, 0}, 0);
       t.speed(0.9).spiral(30, 150, 900);
       return std::move(t).pieces();
     }},
    {"letter_e", "a cursive e: the bar, a loop round over and under its start, out at the "
                 "bottom; no corner", false, false, [] {
       Turtle t({0, 0}, -5);
       t.forward(60).arc(50, -120).arc(80, -150).arc(95, -90).forward(80);
       return std::move(t).pieces();
     }},
    {"signature", "a signature: a stem, a corner into three fast cursive loops, a corner back "
                  "into a fast underline; a hook at the end", false, true, [] {
       Turtle t({0, 0}, 90);
       t.forward(130).corner(-90).speed(1.2).forward(20);
       for (int i = 0; i < 3; ++i) {
         loop(t, 70, 32);
       }
       t.forward(30).corner(165).speed(1.5).forward(330);
       return std::move(t).pieces();
     }},
  };
  return d;
}

/// Uniform in [0, 1) from the raw bits, and a Box-Muller normal: the standard's distributions
/// are implementation-defined, mt19937_64's sequence is not, so the corpus is the same on
/// every standard library.
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {
    const double u1 = 1.0 - uniform();  // in (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

double polyline_length(const std::vector<Vec2>& p) {
  double s = 0.0;
  for (size_t i = 1; i < p.size(); ++i) {
    s += norm(p[i] - p[i - 1]);
  }
  return s;
}

Vec2 unit(Vec2 v) { return (1.0 / norm(v)) * v; }

Vec2 rotate(Vec2 v, double a) {
  return {std::cos(a) * v.x - std::sin(a) * v.y, std::sin(a) * v.x + std::cos(a) * v.y};
}

/// The direction of 'piece' over its first (or last) 'span_px'.
Vec2 end_direction(const std::vector<Vec2>& p, bool at_start, double span_px) {
  const size_t k = std::min(p.size() - 1, static_cast<size_t>(span_px / kStepPx));
  return at_start ? unit(p[k] - p[0]) : unit(p.back() - p[p.size() - 1 - k]);
}

/// Radius of curvature at every sample of 'p' from the circle through the samples 'half'
/// steps before and after (infinite on a straight).
std::vector<double> radii(const std::vector<Vec2>& p, size_t half) {
  std::vector<double> r(p.size(), INFINITY);
  for (size_t i = half; i + half < p.size(); ++i) {
    const Vec2 a = p[i - half], b = p[i], c = p[i + half];
    const double area2 = std::abs(cross(b - a, c - a));
    if (area2 > 1e-12) {
      r[i] = norm(b - a) * norm(c - b) * norm(c - a) / (2.0 * area2);
    }
  }
  // The ends take the nearest value.
  for (size_t i = 0; i < half && i < p.size(); ++i) {
    r[i] = r[std::min(half, p.size() - 1)];
    r[p.size() - 1 - i] = r[p.size() - 1 - std::min(half, p.size() - 1)];
  }
  return r;
}

/// 'v' rounded to 'per_unit'ths: k / per_unit is the double the text "%.Nf" reads back as.
double rounded(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }

}  // namespace

void HandModel::validate() const {
  const auto positive = [](double v, const char* what) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string(what) + " must be a positive number");
    }
  };
  const auto non_negative = [](double v, const char* what) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw std::invalid_argument(std::string(what) + " must be a number >= 0");
    }
  };
  if (image_width_px <= 0 || image_height_px <= 0) {
    throw std::invalid_argument("image_width_px and image_height_px must be positive");
  }
  positive(fps, "fps");
  positive(peak_speed_px_s, "peak_speed_px_s");
  if (!(corner_speed_fraction > 0.0 && corner_speed_fraction <= 1.0)) {
    throw std::invalid_argument("corner_speed_fraction must be in (0, 1]");
  }
  positive(power_law_radius_px, "power_law_radius_px");
  non_negative(tremor_rms_px, "tremor_rms_px");
  positive(tremor_min_hz, "tremor_min_hz");
  if (!(std::isfinite(tremor_max_hz) && tremor_max_hz >= tremor_min_hz)) {
    throw std::invalid_argument("tremor_max_hz must be a number >= tremor_min_hz");
  }
  non_negative(noise_px, "noise_px");
  positive(hook_length_px, "hook_length_px");
  if (!(hook_opening_rad > 0.0 && hook_opening_rad < kPi / 2.0)) {
    throw std::invalid_argument("hook_opening_rad must be in (0, pi/2)");
  }
  non_negative(margin_px, "margin_px");
}

const std::vector<std::string>& corpus_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Design& d : designs()) {
      n.emplace_back(d.name);
    }
    return n;
  }();
  return names;
}

CorpusStroke make_corpus_stroke(std::string_view name, const HandModel& hand) {
  hand.validate();
  const auto& all = designs();
  const auto it = std::find_if(all.begin(), all.end(),
                               [&](const Design& d) { return name == d.name; });
  if (it == all.end()) {
    std::string known;
    for (const auto& n : corpus_names()) {
      known += (known.empty() ? "" : ", ") + n;
    }
    throw std::invalid_argument("unknown corpus stroke '" + std::string(name) + "' (known: " +
                                known + ")");
  }
  const auto index = static_cast<uint64_t>(it - all.begin());
  Random rng(hand.seed * 1000003ULL + index);
  CorpusStroke out;
  out.name = it->name;
  out.description = it->description;
  out.hook_start = it->hook_start;
  out.hook_end = it->hook_end;

  std::vector<Piece> pieces = it->draw();
  for (size_t i = 0; i + 1 < pieces.size(); ++i) {
    out.corners_px.push_back(pieces[i].points.back());
  }
  for (const Piece& p : pieces) {
    out.ideal_px.insert(out.ideal_px.end(), p.points.begin() + (out.ideal_px.empty() ? 0 : 1),
                        p.points.end());
  }
  out.ideal_length_px = polyline_length(out.ideal_px);
  // A hook: a short straight flick that meets the glyph with a turn of pi - opening, to a
  // side drawn at random.
  const auto hook = [&](bool at_start) {
    const std::vector<Vec2>& end = at_start ? pieces.front().points : pieces.back().points;
    const Vec2 d = end_direction(end, at_start, 2.0 * hand.hook_length_px);
    const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
    const Vec2 meet = at_start ? end.front() : end.back();
    const Vec2 far = meet + hand.hook_length_px *
                              rotate(at_start ? d : -1.0 * d, side * hand.hook_opening_rad);
    Piece h;
    h.speed = 0.7;
    const int n = static_cast<int>(std::ceil(hand.hook_length_px / kStepPx));
    for (int i = 0; i <= n; ++i) {
      const double w = static_cast<double>(i) / n;
      h.points.push_back(at_start ? far + w * (meet - far) : meet + w * (far - meet));
    }
    out.hooks_px.push_back(meet);
    return h;
  };
  if (out.hook_start) {
    pieces.insert(pieces.begin(), hook(true));
  }
  if (out.hook_end) {
    pieces.push_back(hook(false));
  }

  // Into the image: the bounding box's centre at the image's, mirrored if the camera faces
  // the user.
  Vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  for (const Piece& p : pieces) {
    for (const Vec2 q : p.points) {
      lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
      hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
    }
  }
  const Vec2 box_centre = 0.5 * (lo + hi);
  const Vec2 image_centre{0.5 * (hand.image_width_px - 1), 0.5 * (hand.image_height_px - 1)};
  const auto to_image = [&](Vec2 q) {
    const Vec2 r = q - box_centre;
    return image_centre + Vec2{hand.mirror ? -r.x : r.x, r.y};
  };
  if (hi.x - lo.x > hand.image_width_px - 1 - 2.0 * hand.margin_px ||
      hi.y - lo.y > hand.image_height_px - 1 - 2.0 * hand.margin_px) {
    throw std::invalid_argument("corpus stroke '" + out.name + "' (" +
                                std::to_string(hi.x - lo.x) + " x " +
                                std::to_string(hi.y - lo.y) + " px) does not fit the image "
                                "within margin_px");
  }
  for (Piece& p : pieces) {
    std::transform(p.points.begin(), p.points.end(), p.points.begin(), to_image);
  }
  for (auto* v : {&out.corners_px, &out.hooks_px, &out.ideal_px}) {
    std::transform(v->begin(), v->end(), v->begin(), to_image);
  }

  // The hand's speed along each piece: peak * piece factor * envelope * power law, the
  // envelope c + (1 - c) (4 sigma (1 - sigma))^(2/3) over the piece's share sigma of its
  // length (minimum-jerk's v ~ s^(2/3) leaving a corner), the power law (r / r0)^(1/3) below
  // r0. Times from dt = ds / v (trapezoids).
  std::vector<Vec2> path;
  std::vector<double> times;
  for (const Piece& p : pieces) {
    const std::vector<double> r = radii(p.points, 8);  // the circle over +-4 px
    const double length = polyline_length(p.points);
    const double c = hand.corner_speed_fraction;
    double s = 0.0;
    double v_prev = 0.0;
    for (size_t i = 0; i < p.points.size(); ++i) {
      if (i > 0) {
        s += norm(p.points[i] - p.points[i - 1]);
      }
      const double sigma = std::clamp(s / length, 0.0, 1.0);
      const double envelope = c + (1.0 - c) * std::pow(4.0 * sigma * (1.0 - sigma), 2.0 / 3.0);
      const double power = std::min(1.0, std::cbrt(r[i] / hand.power_law_radius_px));
      const double v = hand.peak_speed_px_s * p.speed * envelope * power;
      if (path.empty()) {
        path.push_back(p.points[i]);
        times.push_back(0.0);
      } else if (i > 0) {
        const double ds = norm(p.points[i] - p.points[i - 1]);
        path.push_back(p.points[i]);
        times.push_back(times.back() + 2.0 * ds / (v + v_prev));
      }
      v_prev = v;
    }
  }

  // Tremor: per axis kTremorSines sines of random frequency in the band and random phase,
  // scaled to tremor_rms_px; detector noise: white, noise_px per axis.
  struct Sine {
    double amplitude, hz, phase;
  };
  std::array<std::array<Sine, kTremorSines>, 2> tremor{};
  for (auto& axis : tremor) {
    double power = 0.0;
    for (Sine& s : axis) {
      s = {rng.uniform(0.5, 1.0), rng.uniform(hand.tremor_min_hz, hand.tremor_max_hz),
           rng.uniform(0.0, 2.0 * kPi)};
      power += 0.5 * s.amplitude * s.amplitude;
    }
    for (Sine& s : axis) {
      s.amplitude *= hand.tremor_rms_px / std::sqrt(power);
    }
  }
  const auto shake = [&](const std::array<Sine, kTremorSines>& axis, double t) {
    double v = 0.0;
    for (const Sine& s : axis) {
      v += s.amplitude * std::sin(2.0 * kPi * s.hz * t + s.phase);
    }
    return v;
  };

  // The camera: one point per frame, linear between the geometry's samples.
  size_t j = 0;
  for (uint64_t frame = 0;; ++frame) {
    const double t = static_cast<double>(frame) / hand.fps;
    if (t > times.back()) {
      break;
    }
    while (j + 2 < times.size() && times[j + 1] < t) {
      ++j;
    }
    const double w = std::clamp((t - times[j]) / (times[j + 1] - times[j]), 0.0, 1.0);
    const Vec2 q = path[j] + w * (path[j + 1] - path[j]);
    const Vec2 seen{q.x + shake(tremor[0], t) + hand.noise_px * rng.normal(),
                    q.y + shake(tremor[1], t) + hand.noise_px * rng.normal()};
    if (seen.x < hand.margin_px / 2 || seen.y < hand.margin_px / 2 ||
        seen.x > hand.image_width_px - 1 - hand.margin_px / 2 ||
        seen.y > hand.image_height_px - 1 - hand.margin_px / 2) {
      throw std::invalid_argument("corpus stroke '" + out.name + "' leaves the image");
    }
    out.points_px.push_back({rounded(seen.x, 1e3), rounded(seen.y, 1e3)});
    out.t_s.push_back(rounded(t, 1e6));
  }
  return out;
}

std::vector<CorpusStroke> make_corpus(const HandModel& hand) {
  std::vector<CorpusStroke> out;
  for (const std::string& name : corpus_names()) {
    out.push_back(make_corpus_stroke(name, hand));
  }
  return out;
}

std::string corpus_csv(const CorpusStroke& stroke) {
  std::string text = "# airpath stroke corpus: " + stroke.name + ", " + stroke.description +
                     "\n# written by make_strokes (airpath_planning/stroke_corpus.hpp); "
                     "regenerate, do not edit\n";
  char line[96];
  std::snprintf(line, sizeof line, "# %zu points, %zu corner(s), glyph length %.1f px\n",
                stroke.points_px.size(), stroke.corners_px.size(), stroke.ideal_length_px);
  text += line;
  text += "x_px,y_px,t_s\n";
  for (size_t i = 0; i < stroke.points_px.size(); ++i) {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.6f\n", stroke.points_px[i].x,
                  stroke.points_px[i].y, stroke.t_s[i]);
    text += line;
  }
  return text;
}

Plan plan_corpus_stroke(const CorpusStroke& stroke, const TrajectoryLimits& limits) {
  PlannerSettings settings;
  settings.mapping.fit_size_m = kCorpusFitSizeM;
  settings.limits = limits;
  return PlannerCore(settings).plan(stroke.points_px, Pose2{});
}

}  // namespace airpath::planning
