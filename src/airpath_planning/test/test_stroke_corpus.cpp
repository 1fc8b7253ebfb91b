// Copyright 2026 airpath developers. Apache-2.0.
// The stroke corpus: the committed CSVs (AIRPATH_STROKES_DIR) are what make_strokes
// (MAKE_STROKES_EXE) writes, and every stroke has the properties it was designed with.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "airpath_planning/point_csv.hpp"
#include "airpath_planning/stroke_corpus.hpp"

namespace {

namespace fs = std::filesystem;
using airpath::planning::CorpusStroke;
using airpath::planning::HandModel;
using airpath::planning::Vec2;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// What each stroke was designed with: corners of the glyph, hooks at its ends.
struct Designed {
  size_t corners;
  bool hook_start;
  bool hook_end;
};
const std::map<std::string, Designed> kDesigned{
  {"digit_2", {1, true, false}},  {"digit_3", {1, true, true}},   {"digit_7", {1, false, true}},
  {"letter_L", {1, false, false}}, {"letter_M", {3, true, false}}, {"letter_S", {0, false, true}},
  {"spiral", {0, false, false}},  {"letter_e", {0, false, false}}, {"signature", {2, false, true}},
};

double length(const std::vector<Vec2>& p) {
  double s = 0.0;
  for (size_t i = 1; i < p.size(); ++i) {
    s += norm(p[i] - p[i - 1]);
  }
  return s;
}

/// Places where 'p' turns by more than 'min_turn_rad' between the chords to the points at
/// least 'window_px' before and after: the sharpest point of each run of such points, runs
/// closer than 2 'window_px' merged (tremor may dip one point below the bound).
std::vector<Vec2> sharp_turns(const std::vector<Vec2>& p, double window_px, double min_turn_rad) {
  struct Turn {
    Vec2 at;
    double rad;
  };
  std::vector<Turn> out;
  for (size_t i = 0; i < p.size(); ++i) {
    size_t a = i, b = i;
    while (a > 0 && norm(p[i] - p[a]) < window_px) {
      --a;
    }
    while (b + 1 < p.size() && norm(p[b] - p[i]) < window_px) {
      ++b;
    }
    if (norm(p[i] - p[a]) < window_px || norm(p[b] - p[i]) < window_px) {
      continue;
    }
    const Vec2 u = p[i] - p[a], v = p[b] - p[i];
    const double turn = std::abs(std::atan2(cross(u, v), u.x * v.x + u.y * v.y));
    if (turn <= min_turn_rad) {
      continue;
    }
    if (!out.empty() && norm(out.back().at - p[i]) < 2.0 * window_px) {
      if (turn > out.back().rad) {
        out.back() = {p[i], turn};
      }
    } else {
      out.push_back({p[i], turn});
    }
  }
  std::vector<Vec2> at;
  for (const Turn& t : out) {
    at.push_back(t.at);
  }
  return at;
}

// Tests that make_strokes writes exactly the committed files, no more, no fewer: the corpus
// cannot drift from its generator.
TEST(StrokeCorpus, make_strokes_rewrites_the_committed_files_byte_for_byte) {
  const fs::path dir = fs::temp_directory_path() / ("airpath_strokes_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string cmd = "'" + std::string(MAKE_STROKES_EXE) + "' --out '" + dir.string() +
                          "' > /dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  std::set<std::string> written, committed;
  for (const auto& e : fs::directory_iterator(dir)) {
    written.insert(e.path().filename().string());
  }
  for (const auto& e : fs::directory_iterator(AIRPATH_STROKES_DIR)) {
    if (e.path().extension() == ".csv") {
      committed.insert(e.path().filename().string());
    }
  }
  EXPECT_EQ(written, committed);
  EXPECT_EQ(written.size(), airpath::planning::corpus_names().size());
  for (const std::string& name : written) {
    EXPECT_EQ(slurp(dir / name), slurp(fs::path(AIRPATH_STROKES_DIR) / name))
      << name << " differs from the generator's output: run make_strokes --out "
      << AIRPATH_STROKES_DIR;
  }
  fs::remove_all(dir);
}

// Tests that a committed file reads back, with the planner's reader, as exactly the
// generator's points, and that its times are the camera's frames (1/30 s apart from 0).
TEST(StrokeCorpus, committed_files_read_back_as_the_points_at_the_camera_frames) {
  for (const CorpusStroke& s : airpath::planning::make_corpus()) {
    const fs::path file = fs::path(AIRPATH_STROKES_DIR) / (s.name + ".csv");
    std::ifstream in(file);
    const auto table = airpath::planning::read_points_csv(in, file.string());
    EXPECT_EQ(table.points, s.points_px) << s.name;
    ASSERT_EQ(s.t_s.size(), s.points_px.size());
    for (size_t i = 0; i < s.t_s.size(); ++i) {
      EXPECT_NEAR(s.t_s[i], static_cast<double>(i) / 30.0, 1e-6) << s.name << " " << i;
    }
  }
}

// Tests the designed corners and hooks: the generator reports them, and the seen points turn
// by more than 60 deg (between chords of 10 px) exactly there, within 12 px, and nowhere
// else: tremor, noise, loops and the spiral's centre (radius 30 px: 20 px turn 38 deg) stay
// below it.
TEST(StrokeCorpus, each_stroke_turns_sharply_at_its_designed_corners_and_hooks_only) {
  constexpr double kMinTurn = 60.0 * std::numbers::pi / 180.0;
  for (const CorpusStroke& s : airpath::planning::make_corpus()) {
    ASSERT_TRUE(kDesigned.count(s.name)) << s.name;
    const Designed& d = kDesigned.at(s.name);
    EXPECT_EQ(s.corners_px.size(), d.corners) << s.name;
    EXPECT_EQ(s.hook_start, d.hook_start) << s.name;
    EXPECT_EQ(s.hook_end, d.hook_end) << s.name;
    std::vector<Vec2> expected = s.corners_px;
    expected.insert(expected.end(), s.hooks_px.begin(), s.hooks_px.end());
    EXPECT_EQ(s.hooks_px.size(), size_t{d.hook_start} + size_t{d.hook_end}) << s.name;
    const std::vector<Vec2> found = sharp_turns(s.points_px, 10.0, kMinTurn);
    EXPECT_EQ(found.size(), expected.size()) << s.name;
    const auto near = [](const std::vector<Vec2>& set, Vec2 p) {
      return std::any_of(set.begin(), set.end(), [&](Vec2 q) { return norm(q - p) <= 12.0; });
    };
    for (const Vec2 c : expected) {
      EXPECT_TRUE(near(found, c)) << s.name << ": no sharp turn at (" << c.x << ", " << c.y
                                  << ")";
    }
    for (const Vec2 f : found) {
      EXPECT_TRUE(near(expected, f)) << s.name << ": a sharp turn not designed at (" << f.x
                                     << ", " << f.y << ")";
    }
  }
}

// Tests length, point count and speed: the seen stroke is about as long as the glyph plus its
// hooks (18 px each) and its tremor, but no more than 25 % longer; it takes 1.5-8 s at 30 fps
// like a hand drawing a 300 px glyph; the hand is at most half as fast within 15 px of a
// corner as over the whole stroke; every point keeps the synthetic ball (12 px) in the image.
TEST(StrokeCorpus, each_stroke_has_a_hand_like_length_duration_and_speed) {
  const HandModel hand;
  for (const CorpusStroke& s : airpath::planning::make_corpus(hand)) {
    const double hooks_px = hand.hook_length_px * static_cast<double>(s.hooks_px.size());
    const double seen = length(s.points_px);
    // The frames' chords cut the curves (15 px chords on the signature's 32 px loops lose
    // about 0.1 px each), which the tremor no longer makes up: at least 99 % of it.
    EXPECT_GT(seen, 0.99 * (s.ideal_length_px + hooks_px)) << s.name;
    EXPECT_LT(seen, 1.25 * (s.ideal_length_px + hooks_px)) << s.name;
    EXPECT_GT(s.ideal_length_px, 400.0) << s.name;
    const double duration = s.t_s.back();
    EXPECT_GE(duration, 1.5) << s.name;
    EXPECT_LE(duration, 8.0) << s.name;
    EXPECT_EQ(s.points_px.size(), static_cast<size_t>(std::lround(duration * 30.0)) + 1)
      << s.name;
    double corner_s = 0.0, corner_t = 0.0;
    for (size_t i = 1; i < s.points_px.size(); ++i) {
      for (const Vec2 c : s.corners_px) {
        if (norm(s.points_px[i] - c) < 15.0) {
          corner_s += norm(s.points_px[i] - s.points_px[i - 1]);
          corner_t += s.t_s[i] - s.t_s[i - 1];
          break;
        }
      }
    }
    if (!s.corners_px.empty()) {
      ASSERT_GT(corner_t, 0.0) << s.name;
      EXPECT_LT(corner_s / corner_t, 0.5 * seen / duration) << s.name;
    }
    for (const Vec2 p : s.points_px) {
      EXPECT_TRUE(p.x >= 12.0 && p.y >= 12.0 && p.x <= 627.0 && p.y <= 467.0)
        << s.name << " (" << p.x << ", " << p.y << ")";
    }
  }
}

// Tests that the seed draws the tremor, noise and hook sides: another seed gives other points
// but the same glyph; the same seed the same points.
TEST(StrokeCorpus, the_seed_changes_the_hand_not_the_glyph) {
  HandModel other;
  other.seed = 2;
  const CorpusStroke a = airpath::planning::make_corpus_stroke("digit_2");
  const CorpusStroke b = airpath::planning::make_corpus_stroke("digit_2", other);
  EXPECT_EQ(a.points_px, airpath::planning::make_corpus_stroke("digit_2").points_px);
  EXPECT_NE(a.points_px, b.points_px);
  EXPECT_EQ(a.corners_px, b.corners_px);
  EXPECT_EQ(a.ideal_px, b.ideal_px);
  HandModel calm;
  calm.tremor_rms_px = 0.0;
  calm.noise_px = 0.0;
  // Without tremor and noise every seen point lies on the glyph or a hook (0.5 px samples).
  const CorpusStroke c = airpath::planning::make_corpus_stroke("letter_L", calm);
  for (const Vec2 p : c.points_px) {
    double d = INFINITY;
    for (const Vec2 q : c.ideal_px) {
      d = std::min(d, norm(p - q));
    }
    EXPECT_LT(d, 0.5) << p.x << ", " << p.y;
  }
}

// Tests the planner on the corpus as the benchmarks plan it (plan_corpus_stroke): it stops
// at every designed corner and nowhere else (within 2 cm on the floor), it removes every
// designed hook and no other start or end, and the plan lies within issue 22's 2 mm RMS of
// the drawn points.
TEST(StrokeCorpus, the_planner_finds_the_designed_corners_and_removes_the_designed_hooks) {
  const airpath::planning::PlannerSettings settings;
  for (const CorpusStroke& s : airpath::planning::make_corpus()) {
    const airpath::planning::Plan plan =
      airpath::planning::plan_corpus_stroke(s, airpath::planning::TrajectoryLimits{});
    // Floor point k is the kept image point k: a designed place (noise-free) on the floor is
    // the nearest seen point's.
    const std::vector<Vec2> kept =
      airpath::planning::drop_jitter(s.points_px, settings.min_point_spacing_px);
    ASSERT_EQ(kept.size(), plan.floor_points.size()) << s.name;
    const auto on_floor = [&](Vec2 px) {
      size_t best = 0;
      for (size_t k = 1; k < kept.size(); ++k) {
        if (norm(kept[k] - px) < norm(kept[best] - px)) {
          best = k;
        }
      }
      return plan.floor_points[best];
    };
    ASSERT_EQ(plan.corners.size(), s.corners_px.size()) << s.name;
    for (size_t k = 0; k < plan.corners.size(); ++k) {
      const auto& q = plan.trajectory[plan.corners[k].index];
      EXPECT_LT(norm(Vec2{q.x_m, q.y_m} - on_floor(s.corners_px[k])), 0.02)
        << s.name << " corner " << k;
    }
    const airpath::planning::ConditionedStroke c =
      airpath::planning::condition_stroke(plan.floor_points, settings.conditioning);
    EXPECT_EQ(c.hook_points_start > 0, s.hook_start) << s.name;
    EXPECT_EQ(c.hook_points_end > 0, s.hook_end) << s.name;
    size_t hook = 0;
    if (s.hook_start) {
      EXPECT_LT(norm(c.segments.front().front() - on_floor(s.hooks_px[hook++])), 0.02) << s.name;
    }
    if (s.hook_end) {
      EXPECT_LT(norm(c.segments.back().back() - on_floor(s.hooks_px[hook])), 0.02) << s.name;
    }
    EXPECT_LE(plan.fidelity_rms_mm, 2.0) << s.name;
  }
}

TEST(StrokeCorpus, rejects_an_unknown_name_and_a_bad_hand) {
  EXPECT_THROW(airpath::planning::make_corpus_stroke("digit_9"), std::invalid_argument);
  HandModel h;
  h.fps = 0.0;
  EXPECT_THROW(airpath::planning::make_corpus(h), std::invalid_argument);
  h = HandModel{};
  h.tremor_max_hz = 2.0;  // below tremor_min_hz
  EXPECT_THROW(airpath::planning::make_corpus(h), std::invalid_argument);
  h = HandModel{};
  h.image_width_px = 320;  // the glyphs are ~300 px: they do not fit with the margin
  EXPECT_THROW(airpath::planning::make_corpus(h), std::invalid_argument);
}

}  // namespace
