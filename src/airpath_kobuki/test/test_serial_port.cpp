// Copyright 2026 airpath developers. Apache-2.0.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "airpath_core/error.hpp"
#include "airpath_kobuki/serial_port.hpp"

using namespace airpath::kobuki;  // NOLINT
namespace fs = std::filesystem;

namespace {

std::string temp_path(const char* name) {
  return (fs::temp_directory_path() / ("airpath_kobuki_test_" + std::to_string(::getpid())) /
          name)
    .string();
}

/// Counts FdReader notifications and lets the test wait for them (test-side waiting only).
struct Signal {
  std::mutex m;
  std::condition_variable cv;
  int count = 0;
  void notify() {
    std::lock_guard l(m);
    ++count;
    cv.notify_all();
  }
  bool wait_for(int n) {
    std::unique_lock l(m);
    return cv.wait_for(l, std::chrono::seconds(5), [&] { return count >= n; });
  }
};

/// Reads from 'reader' until 'n' bytes arrived or it failed.
FdReader::Batch collect(FdReader& reader, Signal& sig, size_t n) {
  FdReader::Batch all, part;
  for (int wakeups = 1; all.bytes.size() < n && !all.failed; ++wakeups) {
    if (!sig.wait_for(wakeups)) break;
    reader.take(part);
    all.bytes.insert(all.bytes.end(), part.bytes.begin(), part.bytes.end());
    all.failed = part.failed;
    all.error = part.error;
  }
  return all;
}

std::string error_of(const std::string& path) {
  try {
    open_serial(path);
  } catch (const airpath::core::DeviceError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SerialPort, opens_a_pty_slave_raw_at_115200_8n1) {
  Pty pty;
  SerialPort port = open_serial(pty.slave_path());
  termios tio{};
  ASSERT_EQ(::tcgetattr(port.fd.get(), &tio), 0);
  EXPECT_EQ(::cfgetospeed(&tio), static_cast<speed_t>(B115200));
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG), 0u);
  EXPECT_EQ(tio.c_iflag & (IXON | IXOFF | ICRNL), 0u);
  EXPECT_EQ(tio.c_oflag & OPOST, 0u);
  EXPECT_TRUE(port.warnings.empty());
}

TEST(SerialPort, bytes_flow_both_ways_unchanged_through_the_pty) {
  Pty pty;
  SerialPort port = open_serial(pty.slave_path());
  Signal at_driver, at_sim;
  FdReader driver_side(port.fd.get(), [&] { at_driver.notify(); });
  FdReader sim_side(pty.master_fd(), [&] { at_sim.notify(); });
  // Every byte value, CR, LF, XON/XOFF and ^C included: raw mode must not touch them.
  std::vector<uint8_t> all(256);
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<uint8_t>(i);
  ASSERT_TRUE(write_bytes(pty.master_fd(), all));
  EXPECT_EQ(collect(driver_side, at_driver, all.size()).bytes, all);
  ASSERT_TRUE(write_bytes(port.fd.get(), all));
  EXPECT_EQ(collect(sim_side, at_sim, all.size()).bytes, all);
}

TEST(SerialPort, pty_master_never_reads_back_its_own_output) {
  Pty pty;
  const uint8_t hello[] = {0xAA, 0x55, 0x0D, 0x0A};
  ASSERT_TRUE(write_bytes(pty.master_fd(), hello));
  uint8_t buf[16];
  // No echo from the held-open raw slave: nothing to read, and no hang-up either.
  EXPECT_LT(::read(pty.master_fd(), buf, sizeof buf), 0);
  EXPECT_EQ(errno, EAGAIN);
}

TEST(SerialPort, reader_reports_the_loss_when_the_other_end_closes) {
  auto pty = std::make_unique<Pty>();
  SerialPort port = open_serial(pty->slave_path());
  Signal sig;
  FdReader reader(port.fd.get(), [&] { sig.notify(); });
  pty.reset();  // the simulator (or the USB cable) goes away
  const FdReader::Batch b = collect(reader, sig, 1);
  EXPECT_TRUE(b.failed);
  EXPECT_FALSE(b.error.empty());
}

TEST(SerialPort, pty_link_points_at_the_slave_and_is_removed_with_it) {
  const std::string link = temp_path("kobuki");
  {
    Pty pty(link);
    EXPECT_EQ(fs::read_symlink(link).string(), pty.slave_path());
    // A second pty takes the link over (an old one is replaced, not refused).
    Pty second(link);
    EXPECT_EQ(fs::read_symlink(link).string(), second.slave_path());
    SerialPort port = open_serial(link);
    EXPECT_EQ(port.resolved, second.slave_path());
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));
  // A regular file in the way is never replaced.
  { std::ofstream(link) << "precious\n"; }
  try {
    Pty pty(link);
    ADD_FAILURE() << "expected DeviceError";
  } catch (const airpath::core::DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a symlink"), std::string::npos) << e.what();
  }
  fs::remove_all(fs::path(link).parent_path());
}

TEST(SerialPort, missing_device_not_a_tty_and_busy_device_give_clear_errors) {
  const std::string missing = temp_path("nothing_here");
  const std::string e1 = error_of(missing);
  EXPECT_NE(e1.find("cannot open serial device '" + missing + "': No such file or directory"),
            std::string::npos) << e1;
  EXPECT_NE(e1.find("plugged in"), std::string::npos) << e1;
  const std::string e2 = error_of("/dev/null");
  EXPECT_NE(e2.find("'/dev/null' is not a serial device"), std::string::npos) << e2;
  Pty pty;
  SerialPort first = open_serial(pty.slave_path());
  const std::string e3 = error_of(pty.slave_path());
  EXPECT_NE(e3.find("is in use by another process"), std::string::npos) << e3;
  first.fd.reset();
  EXPECT_EQ(error_of(pty.slave_path()), "");  // free again once closed
}

TEST(SerialPort, write_to_a_full_pty_fails_without_blocking) {
  Pty pty;
  // Nobody reads the slave: the master's buffer fills and the write reports it.
  std::vector<uint8_t> block(4096, 0x11);
  std::string error;
  bool ok = true;
  for (int i = 0; i < 1000 && ok; ++i) ok = write_bytes(pty.master_fd(), block, &error);
  EXPECT_FALSE(ok);
  EXPECT_NE(error.find("output buffer full"), std::string::npos) << error;
}
