// Copyright 2026 airpath developers. Apache-2.0.
// make_strokes: writes the stroke corpus (stroke_corpus.hpp) as points CSVs, one per stroke;
// with the defaults, byte for byte the files committed under airpath_planning/strokes/.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "airpath_planning/stroke_corpus.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Writes the stroke corpus: air-drawn strokes as a 30 fps camera sees them"};
  std::string out_dir;
  airpath::planning::HandModel hand;
  app.add_option("--out", out_dir, "folder to write NAME.csv into (created)")->required();
  app.add_option("--seed", hand.seed, "seed of the tremor, noise and hook sides");
  app.add_option("--tremor-rms", hand.tremor_rms_px, "hand tremor, RMS per axis, px");
  app.add_option("--noise", hand.noise_px, "detector noise, 1 sigma per axis, px");
  app.add_option("--peak-speed", hand.peak_speed_px_s, "hand speed on straights, px/s");
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::create_directories(out_dir);
    for (const auto& stroke : airpath::planning::make_corpus(hand)) {
      const std::filesystem::path file = std::filesystem::path(out_dir) / (stroke.name + ".csv");
      std::ofstream out(file, std::ios::binary);
      out << airpath::planning::corpus_csv(stroke);
      if (!out.flush()) {
        throw std::runtime_error(file.string() + ": cannot write");
      }
      std::printf("%-10s %4zu points %6.2f s %d corner(s) hooks %s%s  %s\n",
                  stroke.name.c_str(), stroke.points_px.size(), stroke.t_s.back(),
                  static_cast<int>(stroke.corners_px.size()), stroke.hook_start ? "start " : "",
                  stroke.hook_end ? "end" : "", file.string().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_strokes: %s\n", e.what());
    return 2;
  }
  return 0;
}
