// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_kobuki/serial_port.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/eventfd.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "airpath_core/error.hpp"

namespace airpath::kobuki {
namespace fs = std::filesystem;
namespace {

std::string errno_text(int err) { return std::strerror(err); }

[[noreturn]] void fail(const std::string& message) { throw core::DeviceError(message); }

/// Raw 115200 8N1 without flow control.
void make_raw(int fd, const std::string& path) {
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    fail("cannot read the terminal settings of '" + path + "': " + errno_text(errno));
  }
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // Reads are driven by poll() on a non-blocking descriptor, so VMIN/VTIME only matter to
  // anyone else: return as soon as one byte is there.
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, B115200) != 0 || ::cfsetospeed(&tio, B115200) != 0 ||
      ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    fail("cannot set '" + path + "' to raw 115200 8N1: " + errno_text(errno));
  }
}

/// Sets the FTDI latency timer to 1 ms when the sysfs knob exists; returns a warning or "".
std::string set_ftdi_latency(const std::string& resolved) {
  const std::string name = fs::path(resolved).filename().string();
  const fs::path knob = fs::path("/sys/bus/usb-serial/devices") / name / "latency_timer";
  std::error_code ec;
  if (name.empty() || !fs::exists(knob, ec)) {
    return "";  // not an FTDI adapter (or a pty)
  }
  {
    std::ifstream in(knob);
    int value = -1;
    if (in >> value && value == 1) {
      return "";
    }
  }
  std::ofstream out(knob);
  out << "1\n";
  out.flush();
  if (!out) {
    return "cannot set the FTDI latency timer " + knob.string() +
           " to 1 ms (" + errno_text(errno) + "): packets may arrive in 16 ms bursts; install "
           "the Kobuki udev rule with ATTR{device/latency_timer}=\"1\" or run once as root";
  }
  return "";
}

void request_low_latency(int fd) {
  serial_struct ss{};
  if (::ioctl(fd, TIOCGSERIAL, &ss) == 0) {
    ss.flags |= ASYNC_LOW_LATENCY;
    // Not supported by every driver (nor by ptys): best effort.
    (void)::ioctl(fd, TIOCSSERIAL, &ss);
  }
}

}  // namespace

void UniqueFd::reset() noexcept {
  if (fd_ >= 0) {
    (void)::close(fd_);
    fd_ = -1;
  }
}

SerialPort open_serial(const std::string& path) {
  SerialPort port;
  port.path = path;
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    std::string hint;
    if (err == ENOENT) {
      hint = ": is the Kobuki switched on and plugged in (or the simulator running), and is "
             "the udev rule for /dev/kobuki installed? Otherwise set 'device' (e.g. /dev/ttyUSB0)";
    } else if (err == EACCES) {
      hint = ": add the user to group 'dialout' or install the Kobuki udev rule (MODE 0666)";
    }
    fail("cannot open serial device '" + path + "': " + errno_text(err) + hint);
  }
  port.fd = UniqueFd(fd);
  if (::isatty(fd) == 0) {
    fail("'" + path + "' is not a serial device (not a tty): set 'device' to the Kobuki's port");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    fail("serial device '" + path + "' is in use by another process (another driver or "
         "`airpath kobuki monitor`?): stop it first");
  }
  make_raw(fd, path);
  request_low_latency(fd);
  // Bytes queued before we opened the port are stale.
  (void)::tcflush(fd, TCIOFLUSH);
  std::error_code ec;
  const fs::path resolved = fs::canonical(path, ec);
  port.resolved = ec ? path : resolved.string();
  if (std::string w = set_ftdi_latency(port.resolved); !w.empty()) {
    port.warnings.push_back(std::move(w));
  }
  return port;
}

bool write_bytes(int fd, std::span<const uint8_t> bytes, std::string* error) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (error != nullptr) {
      *error = n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)
                 ? "output buffer full (the other end is not reading)"
                 : (n < 0 ? errno_text(errno) : std::string("nothing written"));
    }
    return false;
  }
  return true;
}

Pty::Pty(const std::string& link) {
  master_ = UniqueFd(::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK));
  if (!master_) {
    fail("cannot open a pseudo-terminal (posix_openpt): " + errno_text(errno) +
         ": is /dev/pts mounted?");
  }
  char name[128] = {};
  if (::grantpt(master_.get()) != 0 || ::unlockpt(master_.get()) != 0 ||
      ::ptsname_r(master_.get(), name, sizeof name) != 0) {
    fail("cannot set up the pseudo-terminal slave: " + errno_text(errno));
  }
  slave_path_ = name;
  slave_hold_ = UniqueFd(::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK));
  if (!slave_hold_) {
    fail("cannot open the pseudo-terminal slave '" + slave_path_ + "': " + errno_text(errno));
  }
  make_raw(slave_hold_.get(), slave_path_);
  if (link.empty()) {
    return;
  }
  const fs::path target(link);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
  }
  const auto status = fs::symlink_status(target, ec);
  if (fs::exists(status) && !fs::is_symlink(status)) {
    fail("pty link '" + link + "' exists and is not a symlink: remove it or choose another "
         "pty_link");
  }
  // Made beside the link and renamed over it, so a driver never sees the path missing or
  // pointing nowhere half-way.
  const fs::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  fs::remove(tmp, ec);
  fs::create_symlink(slave_path_, tmp, ec);
  if (!ec) {
    fs::rename(tmp, target, ec);
  }
  if (ec) {
    fs::remove(tmp, ec);
    fail("cannot create pty link '" + link + "' -> " + slave_path_ + ": " + ec.message());
  }
  link_ = link;
}

Pty::~Pty() {
  if (!link_.empty()) {
    std::error_code ec;
    if (fs::read_symlink(link_, ec) == fs::path(slave_path_)) {
      fs::remove(link_, ec);
    }
  }
}

FdReader::FdReader(int fd, std::function<void()> notify, size_t max_buffered)
: fd_(fd), notify_(std::move(notify)), max_buffered_(max_buffered),
  stop_fd_(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {
  if (!stop_fd_) {
    fail("cannot create an eventfd for the reader thread: " + errno_text(errno));
  }
  thread_ = std::thread([this] { run(); });
}

FdReader::~FdReader() {
  const uint64_t one = 1;
  // Cannot fail short of a closed eventfd; the thread then ends with poll's error anyway.
  (void)!::write(stop_fd_.get(), &one, sizeof one);
  thread_.join();
}

void FdReader::take(Batch& out) {
  out.bytes.clear();
  std::lock_guard lock(mutex_);
  std::swap(out.bytes, pending_.bytes);
  out.first_arrival = pending_.first_arrival;
  out.last_arrival = pending_.last_arrival;
  out.failed = pending_.failed;
  out.error = pending_.error;
  out.dropped_bytes = std::exchange(pending_.dropped_bytes, 0);
}

void FdReader::run() {
  std::vector<uint8_t> buf(4096);
  pollfd fds[2] = {{fd_, POLLIN, 0}, {stop_fd_.get(), POLLIN, 0}};
  auto failed = [this](std::string why) {
    {
      std::lock_guard lock(mutex_);
      pending_.failed = true;
      pending_.error = std::move(why);
    }
    notify_();
  };
  for (;;) {
    const int n = ::poll(fds, 2, -1);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      failed("poll failed: " + errno_text(errno));
      return;
    }
    if (fds[1].revents != 0) {
      return;  // stop requested
    }
    const short ev = fds[0].revents;
    if ((ev & POLLIN) != 0) {
      const ssize_t r = ::read(fd_, buf.data(), buf.size());
      if (r > 0) {
        const auto now = Clock::now();
        {
          std::lock_guard lock(mutex_);
          if (pending_.bytes.empty()) {
            pending_.first_arrival = now;
          }
          pending_.last_arrival = now;
          pending_.bytes.insert(pending_.bytes.end(), buf.begin(), buf.begin() + r);
          if (pending_.bytes.size() > max_buffered_) {
            const size_t excess = pending_.bytes.size() - max_buffered_;
            pending_.bytes.erase(pending_.bytes.begin(),
                                 pending_.bytes.begin() + static_cast<std::ptrdiff_t>(excess));
            pending_.dropped_bytes += excess;
          }
        }
        notify_();
        continue;
      }
      if (r < 0 && (errno == EAGAIN || errno == EINTR)) {
        continue;
      }
      failed(r == 0 ? std::string("end of file (device closed)")
                    : errno_text(errno) + " (device unplugged or simulator stopped?)");
      return;
    }
    if ((ev & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
      failed((ev & POLLNVAL) != 0 ? "descriptor closed" : "device hung up");
      return;
    }
  }
}

}  // namespace airpath::kobuki
