// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_vision/gesture_path.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace airpath::vision {
namespace {

constexpr std::array<std::pair<Figure, std::string_view>, 4> kFigures{{
  {Figure::kCircle, "circle"},
  {Figure::kFigureEight, "figure_eight"},
  {Figure::kSCurve, "s_curve"},
  {Figure::kLine, "line"},
}};

// Samples per figure: the chord error of a 0.3 * 480 px circle is below 1e-3 px.
constexpr int kFigureSamples = 2000;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) {
    return "";
  }
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) {
    return false;
  }
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(out);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') {
    out.emplace_back();
  }
  return out;
}

}  // namespace

std::string_view to_string(Figure figure) {
  for (const auto& [f, name] : kFigures) {
    if (f == figure) {
      return name;
    }
  }
  return "unknown";
}

Figure parse_figure(std::string_view name) {
  std::string known;
  for (const auto& [f, n] : kFigures) {
    if (n == name) {
      return f;
    }
    known += (known.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument("unknown figure '" + std::string(name) + "' (known: " + known + ")");
}

GesturePath GesturePath::figure(Figure figure, cv::Size size, double duration_s) {
  if (!(duration_s > 0.0) || size.width <= 0 || size.height <= 0) {
    throw std::invalid_argument("a figure needs a positive duration and image size");
  }
  const cv::Point2d c(0.5 * (size.width - 1), 0.5 * (size.height - 1));
  const double r = 0.3 * std::min(size.width, size.height);
  const double half_w = std::min(1.5 * r, 0.45 * size.width);
  std::vector<PathPoint> pts;
  pts.reserve(kFigureSamples + 1);
  for (int i = 0; i <= kFigureSamples; ++i) {
    const double u = static_cast<double>(i) / kFigureSamples;
    const double th = 2.0 * M_PI * u;
    cv::Point2d p;
    switch (figure) {
      case Figure::kCircle:
        // y grows downwards, so -sin turns counter-clockwise on screen.
        p = c + cv::Point2d(r * std::cos(th), -r * std::sin(th));
        break;
      case Figure::kFigureEight:
        // Gerono: x = a sin t, y = b sin t cos t; the lobes are b/2 high.
        p = c + cv::Point2d(half_w * std::sin(th), 1.6 * r * std::sin(th) * std::cos(th));
        break;
      case Figure::kSCurve:
        p = c + cv::Point2d(half_w * (2.0 * u - 1.0), -0.8 * r * std::sin(th));
        break;
      case Figure::kLine:
        p = c + cv::Point2d(half_w * (2.0 * u - 1.0), 0.0);
        break;
    }
    pts.push_back({u * duration_s, p});
  }
  return GesturePath(std::move(pts));
}

GesturePath GesturePath::from_points(std::vector<PathPoint> points) {
  if (points.size() < 2) {
    throw std::invalid_argument("a path needs at least 2 points, got " +
                                std::to_string(points.size()));
  }
  for (size_t i = 1; i < points.size(); ++i) {
    if (!(points[i].t_s > points[i - 1].t_s)) {
      throw std::invalid_argument("path times must increase strictly (point " +
                                  std::to_string(i) + ": " + std::to_string(points[i].t_s) +
                                  " s after " + std::to_string(points[i - 1].t_s) + " s)");
    }
  }
  const double t0 = points.front().t_s;
  for (auto& p : points) {
    p.t_s -= t0;
  }
  return GesturePath(std::move(points));
}

GesturePath GesturePath::from_csv(const std::string& file, double speed_px_s) {
  std::ifstream in(file);
  if (!in) {
    throw std::invalid_argument(file + ": cannot open the path file (check the path)");
  }
  std::vector<PathPoint> pts;
  std::vector<int> lines;
  size_t columns = 0;
  bool header_allowed = true;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') {
      continue;
    }
    const auto cells = split(t);
    std::array<double, 3> v{};
    bool numeric = cells.size() == 2 || cells.size() == 3;
    for (size_t i = 0; numeric && i < cells.size(); ++i) {
      numeric = parse_double(cells[i], v[i]);
    }
    if (!numeric) {
      if (header_allowed) {
        header_allowed = false;
        continue;
      }
      throw std::invalid_argument(file + ":" + std::to_string(n) + ": expected `x,y` or " +
                                  "`x,y,t_s` in px and s, got '" + t + "'");
    }
    header_allowed = false;
    if (columns == 0) {
      columns = cells.size();
    } else if (cells.size() != columns) {
      throw std::invalid_argument(file + ":" + std::to_string(n) + ": " +
                                  std::to_string(cells.size()) + " columns after rows of " +
                                  std::to_string(columns));
    }
    pts.push_back({columns == 3 ? v[2] : 0.0, cv::Point2d(v[0], v[1])});
    lines.push_back(n);
  }
  if (columns == 2) {
    if (!(speed_px_s > 0.0)) {
      throw std::invalid_argument(file + ": rows without t_s need a positive path speed");
    }
    std::vector<PathPoint> spaced;
    for (const auto& p : pts) {
      if (!spaced.empty()) {
        const double d = cv::norm(p.p_px - spaced.back().p_px);
        if (d == 0.0) {
          continue;
        }
        spaced.push_back({spaced.back().t_s + d / speed_px_s, p.p_px});
      } else {
        spaced.push_back(p);
      }
    }
    pts = std::move(spaced);
  } else {
    for (size_t i = 1; i < pts.size(); ++i) {
      if (!(pts[i].t_s > pts[i - 1].t_s)) {
        throw std::invalid_argument(file + ":" + std::to_string(lines[i]) +
                                    ": t_s must increase strictly from row to row");
      }
    }
  }
  if (pts.size() < 2) {
    throw std::invalid_argument(file + ": a path needs at least 2 distinct points, found " +
                                std::to_string(pts.size()));
  }
  return from_points(std::move(pts));
}

cv::Point2d GesturePath::at(double t_s) const {
  if (t_s <= points_.front().t_s) {
    return points_.front().p_px;
  }
  if (t_s >= points_.back().t_s) {
    return points_.back().p_px;
  }
  const auto it = std::upper_bound(points_.begin(), points_.end(), t_s,
                                   [](double t, const PathPoint& p) { return t < p.t_s; });
  const PathPoint& b = *it;
  const PathPoint& a = *(it - 1);
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  return a.p_px + w * (b.p_px - a.p_px);
}

}  // namespace airpath::vision
