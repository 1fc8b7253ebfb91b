// Copyright 2026 airpath developers. Apache-2.0.
//
// airpath_bench_hop: one-way latency of one hop between two processes, (a) on the plain
// Cyclone C API and (b) through airpath's Writer/Reader, executor and a component, measured as
// round trip / 2 (as ddsperf does, so no clocks of two processes are compared).
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "airpath_core/error.hpp"
#include "airpath_core/qos.hpp"
#include "child_process.hpp"
#include "ours_hop.hpp"
#include "raw_hop.hpp"
#include "stats.hpp"

namespace airpath::bench {
namespace {

constexpr const char* kUsage =
  "usage: airpath_bench_hop [--quick] [--rounds N] [--roundtrips N] [--warmup N] [--domain D]\n"
  "                         [--timeout S]\n"
  R"(
Prints the median, p90 and p99 one-way latency (round trip / 2 between two processes) of
  (a) raw:     Cyclone C API at both ends: waitset on a read condition, dds_take with loans
  (b) airpath: Writer/Reader + single-threaded Executor at both ends, the far end being the
               component airpath_bench::Pong in a Host
and the ratio (b)/(a). Rounds of the two cases alternate. Exit status 0 whatever the ratio;
1 if a run fails, 2 on bad arguments.

  --quick          3 rounds x 300 round trips, 100 warm-up (a smoke test, not a measurement)
  --rounds N       rounds per case (default 10)
  --roundtrips N   round trips per case and round (default 2000)
  --warmup N       unrecorded round trips per case before the first round (default 1000)
  --domain D       domain of case (a); (b) uses D + 1 (default: derived from the process id)
  --timeout S      discovery, or one round, taking longer than S seconds fails (default 20)
)";

/// Target of the issue: (b) at most 1.3 x (a) at the median.
constexpr double kTargetMedianRatio = 1.3;

enum class Role { kPing, kRawPong, kOursPong };

struct Options {
  Role role = Role::kPing;
  bool help = false;
  size_t rounds = 10;
  size_t roundtrips = 2000;
  size_t warmup = 1000;
  int64_t domain = -1;
  double timeout_s = 20.0;
  int64_t parent = 0;  // pong roles: pid of the pinger
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class T>
T parse_number(std::string_view flag, std::string_view text, T min, T max) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < min || value > max) {
    throw UsageError(std::string(flag) + " expects a number in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + std::string(text) + "'");
  }
  return value;
}

Options parse_options(int argc, char** argv) {
  Options o;
  bool sized = false;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const auto value = [&]() -> std::string_view {
      if (i + 1 >= argc) {
        throw UsageError(std::string(arg) + " needs a value");
      }
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      o.help = true;
    } else if (arg == "--quick") {
      quick = true;
    } else if (arg == "--rounds") {
      o.rounds = parse_number<size_t>(arg, value(), 1, 1000);
      sized = true;
    } else if (arg == "--roundtrips") {
      o.roundtrips = parse_number<size_t>(arg, value(), 1, 10'000'000);
      sized = true;
    } else if (arg == "--warmup") {
      o.warmup = parse_number<size_t>(arg, value(), 0, 10'000'000);
      sized = true;
    } else if (arg == "--domain") {
      // Cyclone's default port mapping allows domains 0..232; (b) needs D + 1.
      o.domain = parse_number<int64_t>(arg, value(), 0, 231);
    } else if (arg == "--timeout") {
      o.timeout_s = parse_number<double>(arg, value(), 0.1, 3600.0);
    } else if (arg == "--role") {
      const std::string_view r = value();
      if (r == "raw-pong") {
        o.role = Role::kRawPong;
      } else if (r == "ours-pong") {
        o.role = Role::kOursPong;
      } else {
        throw UsageError("--role expects raw-pong or ours-pong, got '" + std::string(r) + "'");
      }
    } else if (arg == "--parent") {
      o.parent = parse_number<int64_t>(arg, value(), 1, INT32_MAX);
    } else {
      throw UsageError("unknown argument '" + std::string(arg) + "'");
    }
  }
  if (quick) {
    if (sized) {
      throw UsageError("--quick sets --rounds, --roundtrips and --warmup; give one or the other");
    }
    o.rounds = 3;
    o.roundtrips = 300;
    o.warmup = 100;
  }
  if (o.role != Role::kPing && (o.domain < 0 || o.parent == 0)) {
    throw UsageError("--role needs --domain and --parent");
  }
  return o;
}

// The pong roles run as children of the pinger.
int run_pong(const Options& o) {
  // Die with the pinger even if it is killed before its destructors run...
  (void)prctl(PR_SET_PDEATHSIG, SIGTERM);
  // ...including if that happened before the line above.
  if (getppid() != static_cast<pid_t>(o.parent)) {
    std::fprintf(stderr, "airpath_bench_hop: --role: parent %lld is gone (or never was ours)\n",
                 static_cast<long long>(o.parent));
    return 1;
  }
  const auto domain = static_cast<dds_domainid_t>(o.domain);
  return o.role == Role::kRawPong ? run_raw_pong(domain, hop_topics("raw", o.parent))
                                  : run_ours_pong(domain, hop_topics("ours", o.parent));
}

struct Case {
  const char* label;
  Pinger* pinger;
  ChildProcess* ponger;
  std::vector<int64_t> rtt_ns;
  std::vector<double> round_median_us;
};

[[noreturn]] void fail(Case& c, const std::string& what) {
  throw std::runtime_error(std::string(c.label) + ": " + what + " (ponger pid " +
                           std::to_string(c.ponger->pid()) + " " + c.ponger->status() + ")");
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

SteadyTime deadline_in(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
           std::chrono::duration<double>(seconds));
}

// Writes made before the far end's reader has matched our writer are dropped (volatile), and
// the two processes finish discovery at different times: retry one round trip, 100 ms each
// attempt, until one comes back.
bool handshake(Pinger& p, SteadyTime deadline) {
  while (std::chrono::steady_clock::now() < deadline) {
    const SteadyTime attempt = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    if (p.run(1, std::min(attempt, deadline), nullptr)) {
      return true;
    }
  }
  return false;
}

void print_row(const char* label, const LatencySummary& s) {
  std::printf("%-12s %9zu %11.2f %9.2f %9.2f %10.1f\n", label, s.samples, s.median_us, s.p90_us,
              s.p99_us, s.max_us);
}

void print_report(const Options& o, int64_t domain, const std::array<Case, 2>& cases) {
  const LatencySummary a = summarize_one_way(cases[0].rtt_ns);
  const LatencySummary b = summarize_one_way(cases[1].rtt_ns);
  const double median_ratio = b.median_us / a.median_us;
  const double p99_ratio = b.p99_us / a.p99_us;
  double round_lo = 0.0;
  double round_hi = 0.0;
  for (size_t r = 0; r < o.rounds; ++r) {
    const double q = cases[1].round_median_us[r] / cases[0].round_median_us[r];
    round_lo = r == 0 ? q : std::min(round_lo, q);
    round_hi = r == 0 ? q : std::max(round_hi, q);
  }
  std::printf("airpath_bench_hop: one-way latency = round trip / 2 between two processes\n");
  std::printf("message airpath::msg::Chatter, text \"%s\"; QoS %s (both cases)\n", kPingText,
              core::to_string(core::qos_profile("command")).c_str());
  std::printf("(a) raw      domain %lld: Cyclone C API, waitset on read condition, loaned take\n",
              static_cast<long long>(domain));
  std::printf("(b) airpath  domain %lld: Writer/Reader + Executor(1 thread); far end component "
              "airpath_bench::Pong in a Host\n", static_cast<long long>(domain + 1));
  std::printf("%zu alternating rounds x %zu round trips per case, after %zu warm-up round trips"
              "\n\n", o.rounds, o.roundtrips, o.warmup);
  // Spelled out: printf pads by bytes, and µ takes two.
  std::printf("case           samples   median µs    p90 µs    p99 µs     max µs\n");
  print_row(cases[0].label, a);
  print_row(cases[1].label, b);
  std::printf("\nratio (b)/(a): median %.3f, p99 %.3f; target median <= %.2f: %s\n", median_ratio,
              p99_ratio, kTargetMedianRatio, median_ratio <= kTargetMedianRatio ? "PASS" : "FAIL");
  std::printf("per-round median ratio: %.3f .. %.3f\n", round_lo, round_hi);
  std::fflush(stdout);
}

int run_bench(const Options& o) {
  const pid_t self = getpid();
  // Two domains per run, spread by pid so concurrent runs (ctest -j) do not share one.
  const int64_t domain = o.domain >= 0 ? o.domain : 10 + 2 * (self % 100);
  const HopTopics raw_topics = hop_topics("raw", self);
  const HopTopics ours_topics = hop_topics("ours", self);

  // Endpoints first: the pongers can match nothing before our status masks and handlers exist.
  RawPinger raw(static_cast<dds_domainid_t>(domain), raw_topics);
  OursPinger ours(static_cast<dds_domainid_t>(domain + 1), ours_topics);
  const std::string exe = self_executable();
  const std::string parent = std::to_string(self);
  ChildProcess raw_pong({exe, "--role", "raw-pong", "--domain", std::to_string(domain),
                         "--parent", parent});
  ChildProcess ours_pong({exe, "--role", "ours-pong", "--domain", std::to_string(domain + 1),
                          "--parent", parent});
  std::array<Case, 2> cases{{{"(a) raw", &raw, &raw_pong, {}, {}},
                             {"(b) airpath", &ours, &ours_pong, {}, {}}}};

  for (Case& c : cases) {
    if (!c.pinger->wait_matched(deadline_in(o.timeout_s))) {
      fail(c, "endpoints did not match within " + seconds_text(o.timeout_s));
    }
  }
  for (Case& c : cases) {
    if (!handshake(*c.pinger, deadline_in(o.timeout_s))) {
      fail(c, "no pong within " + seconds_text(o.timeout_s) + " of matching");
    }
    if (!c.pinger->run(o.warmup, deadline_in(o.timeout_s), nullptr)) {
      fail(c, "warm-up did not finish within " + seconds_text(o.timeout_s));
    }
    c.rtt_ns.reserve(o.rounds * o.roundtrips);
  }

  std::vector<int64_t> round_rtt;
  round_rtt.reserve(o.roundtrips);
  for (size_t r = 0; r < o.rounds; ++r) {
    // a b, b a, a b, ...: neither case always runs first.
    for (size_t k = 0; k < cases.size(); ++k) {
      Case& c = cases[r % 2 == 0 ? k : cases.size() - 1 - k];
      round_rtt.clear();
      if (!c.pinger->run(o.roundtrips, deadline_in(o.timeout_s), &round_rtt)) {
        fail(c, "round " + std::to_string(r + 1) + " did not finish within " +
                  seconds_text(o.timeout_s));
      }
      c.round_median_us.push_back(summarize_one_way(round_rtt).median_us);
      c.rtt_ns.insert(c.rtt_ns.end(), round_rtt.begin(), round_rtt.end());
    }
  }

  const bool raw_clean = raw_pong.terminate(std::chrono::milliseconds(2000));
  const bool ours_clean = ours_pong.terminate(std::chrono::milliseconds(2000));
  print_report(o, domain, cases);
  if (!raw_clean || !ours_clean) {
    std::fprintf(stderr, "airpath_bench_hop: a ponger did not exit cleanly: raw %s, airpath %s\n",
                 raw_pong.status().c_str(), ours_pong.status().c_str());
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace airpath::bench

int main(int argc, char** argv) {
  using airpath::bench::Role;
  try {
    const airpath::bench::Options o = airpath::bench::parse_options(argc, argv);
    if (o.help) {
      std::fputs(airpath::bench::kUsage, stdout);
      return 0;
    }
    return o.role == Role::kPing ? airpath::bench::run_bench(o) : airpath::bench::run_pong(o);
  } catch (const airpath::bench::UsageError& e) {
    std::fprintf(stderr, "airpath_bench_hop: %s (see --help)\n", e.what());
    return 2;
  } catch (const airpath::core::ConfigError& e) {
    std::fprintf(stderr, "airpath_bench_hop: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "airpath_bench_hop: %s\n", e.what());
    return 1;
  }
}
