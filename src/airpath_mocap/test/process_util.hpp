// Copyright 2026 airpath developers. Apache-2.0.
// Runs a shell command for the CLI tests: exit code, stdout and stderr.
#ifndef AIRPATH_MOCAP__TEST__PROCESS_UTIL_HPP_
#define AIRPATH_MOCAP__TEST__PROCESS_UTIL_HPP_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

namespace airpath::mocap::test {

struct Run {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline Run run(const std::string& command) {
  static int counter = 0;
  const std::string err_file = "/tmp/airpath_mocap_test_" + std::to_string(getpid()) + "_" +
                               std::to_string(counter++) + ".err";
  Run r;
  FILE* p = popen((command + " 2>" + err_file).c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) {
    r.out.append(buf, n);
  }
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::remove(err_file.c_str());
  return r;
}

/// The number after "key": in a JSON text (first occurrence), NaN when absent.
inline double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  return std::regex_search(json, m, re) ? std::stod(m[1]) : std::nan("");
}

/// The string after "key": in a JSON text (first occurrence), "" when absent.
inline std::string json_string(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": \"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(json, m, re) ? std::string(m[1]) : std::string();
}

inline std::string cli() {
  return AIRPATH_MOCAP_CLI;
}

}  // namespace airpath::mocap::test

#endif  // AIRPATH_MOCAP__TEST__PROCESS_UTIL_HPP_
