// Copyright 2026 airpath developers. Apache-2.0.
// Runs the built `airpath-spline` executable (AIRPATH_SPLINE_EXE, set by CMake).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

class SplineCli : public ::testing::Test {
 protected:
  void SetUp() override {
    exe_ = AIRPATH_SPLINE_EXE;
    ASSERT_TRUE(fs::exists(exe_)) << exe_;
    dir_ = fs::temp_directory_path() / ("airpath_spline_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  // Runs airpath-spline with 'args'; returns the exit code and keeps stderr in err_.
  int run(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = "'" + exe_ + "' " + args + " 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    err_ = ss.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::vector<std::vector<double>> read_csv(const std::string& path, std::string* header) {
    std::ifstream in(dir_ / path);
    std::getline(in, *header);
    std::vector<std::vector<double>> rows;
    std::string line;
    while (std::getline(in, line)) {
      std::vector<double> row;
      std::stringstream ss(line);
      std::string field;
      while (std::getline(ss, field, ',')) {
        row.push_back(std::stod(field));
      }
      rows.push_back(row);
    }
    return rows;
  }

  std::string exe_;
  fs::path dir_;
  std::string err_;
};

const char* kPoints = "x,y\n0,0\n1,2\n2,1\n4,1.5\n5,3\n";

}  // namespace

// With uniform parameters and K samples per segment, the rows at t = 0, 1, ..., n are the
// data points.
TEST_F(SplineCli, uniform_rows_at_integer_t_are_the_data_points) {
  const std::string in = write("pts.csv", kPoints);
  ASSERT_EQ(run("--in " + in + " --out " + (dir_ / "curve.csv").string() +
                " --param uniform --samples-per-segment 4"), 0) << err_;
  std::string header;
  const auto rows = read_csv("curve.csv", &header);
  EXPECT_EQ(header, "t,x,y");
  ASSERT_EQ(rows.size(), 4u * 4u + 1u);
  const double data[5][2] = {{0, 0}, {1, 2}, {2, 1}, {4, 1.5}, {5, 3}};
  for (int k = 0; k <= 4; ++k) {
    const auto& r = rows[4 * k];
    EXPECT_EQ(r[0], k);
    EXPECT_NEAR(r[1], data[k][0], 1e-9 * 5);
    EXPECT_NEAR(r[2], data[k][1], 1e-9 * 5);
  }
  EXPECT_NE(err_.find("5 points"), std::string::npos) << err_;
}

TEST_F(SplineCli, step_samples_by_arc_length) {
  const std::string in = write("pts.csv", kPoints);
  ASSERT_EQ(run("--in " + in + " --out " + (dir_ / "curve.csv").string() + " --step 0.05"), 0)
    << err_;
  std::string header;
  const auto rows = read_csv("curve.csv", &header);
  ASSERT_GT(rows.size(), 100u);  // the curve is longer than 6 units
  for (size_t i = 1; i < rows.size(); ++i) {
    const double chord = std::hypot(rows[i][1] - rows[i - 1][1], rows[i][2] - rows[i - 1][2]);
    EXPECT_LE(chord, 0.05 + 1e-9);  // a chord is never longer than its arc
    EXPECT_GT(chord, 0.04);
    EXPECT_GT(rows[i][0], rows[i - 1][0]);
  }
}

TEST_F(SplineCli, trajectory_writes_the_timed_columns) {
  const std::string in = write("pts.csv", "x_m,y_m\n0,0\n0.3,0.1\n0.6,0\n0.9,-0.1\n");
  ASSERT_EQ(run("--in " + in + " --out " + (dir_ / "traj.csv").string() +
                " --trajectory --step 0.01 --v-max 0.3"), 0) << err_;
  std::string header;
  const auto rows = read_csv("traj.csv", &header);
  EXPECT_EQ(header, "s_m,t_s,x_m,y_m,yaw_rad,kappa_1_m,v_m_s");
  ASSERT_GT(rows.size(), 90u);
  EXPECT_EQ(rows.front()[6], 0.0);
  EXPECT_EQ(rows.back()[6], 0.0);
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GT(rows[i][1], rows[i - 1][1]);
    EXPECT_LE(rows[i][6], 0.3);
  }
}

TEST_F(SplineCli, bad_input_gives_one_error_line_and_exit_code_2) {
  const std::string out = " --out " + (dir_ / "o.csv").string();
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
    {"--in " + (dir_ / "missing.csv").string() + out, "cannot open"},
    {"--in " + write("bad.csv", "1,2\n3,x\n") + out, "bad.csv:2: 'x' is not a number"},
    {"--in " + write("one.csv", "1,2\n") + out, "at least 2 points, got 1"},
    {"--in " + write("same.csv", "1,2\n1,2\n") + out, "coincide"},
    {"--in " + write("ok.csv", kPoints) + out + " --param chordal",
     "uniform, chord or centripetal"},
    {"--in " + write("ok.csv", kPoints) + out + " --step 0.1 --samples-per-segment 3", "excludes"},
    {"--in " + write("ok.csv", kPoints) + out + " --trajectory --samples-per-segment 3",
     "use --step"},
    {"--in " + write("ok.csv", kPoints) + out + " --step -1", "--step must be a positive"},
    {"--in " + write("ok.csv", kPoints) + " --out " + (dir_ / "no/such/dir.csv").string(),
     "cannot open"},
    {out, "--in is required"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(run(c.args), 2) << c.args;
    EXPECT_NE(err_.find(c.message), std::string::npos) << c.args << "\n" << err_;
    EXPECT_EQ(err_.find('\n'), err_.size() - 1) << "one line expected:\n" << err_;
    EXPECT_EQ(err_.rfind("airpath spline: ", 0), 0u) << err_;
  }
}

TEST_F(SplineCli, help_exits_0) {
  EXPECT_EQ(run("--help > /dev/null"), 0);
}
