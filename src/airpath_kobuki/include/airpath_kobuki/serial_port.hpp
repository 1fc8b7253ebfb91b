// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_KOBUKI__SERIAL_PORT_HPP_
#define AIRPATH_KOBUKI__SERIAL_PORT_HPP_

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

/// Serial devices and pseudo-terminals: raw termios, a reader thread that blocks in poll(),
/// and a pty pair for the simulated robot. No DDS here; failures throw core::DeviceError.
namespace airpath::kobuki {

/// Owns a file descriptor.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) noexcept : fd_(fd) {}
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  UniqueFd(UniqueFd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  ~UniqueFd() { reset(); }
  int get() const noexcept { return fd_; }
  explicit operator bool() const noexcept { return fd_ >= 0; }
  void reset() noexcept;

 private:
  int fd_ = -1;
};

/// An open serial port.
struct SerialPort {
  UniqueFd fd;                        ///< non-blocking, raw, 115200 8N1
  std::string path;                   ///< as given
  std::string resolved;               ///< after symlinks (/dev/kobuki -> /dev/ttyUSB0)
  std::vector<std::string> warnings;  ///< e.g. the FTDI latency timer could not be set
};

/// Opens 'path' as the Kobuki wants it (kobuki.md §1): 115200 baud, 8N1, raw (no echo, no
/// line editing, no CR/LF mapping), no RTS/CTS or XON/XOFF flow control, CLOCAL; the port is
/// locked with flock() so a second driver cannot share it; stale input is flushed. On an FTDI
/// adapter the sysfs latency timer is set to 1 ms (the kernel's 16 ms causes "malformed
/// sub-payload" errors, kobuki#382) and ASYNC_LOW_LATENCY is requested where supported.
///
/// Throws core::DeviceError with one line saying what failed, on which path, and what to do.
SerialPort open_serial(const std::string& path);

/// Writes all of 'bytes' to the non-blocking 'fd'. Returns false (and writes what it could)
/// if the device would block or failed; 'error' then says why.
bool write_bytes(int fd, std::span<const uint8_t> bytes, std::string* error = nullptr);

/// A pseudo-terminal pair for a simulated device: the master end for the simulator, the slave
/// path for the unchanged driver. The slave is also held open here and set raw, so the master
/// never sees a hang-up (which would make poll() spin) while no driver is attached, and echo
/// never reflects the simulator's own output back to it.
class Pty {
 public:
  /// Opens a pair; with a non-empty 'link', also points the symlink 'link' at the slave
  /// (replacing an older symlink, never a file; parent folders are created).
  /// Throws core::DeviceError.
  explicit Pty(const std::string& link = "");
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  /// Removes the symlink (if it still points here) and closes both ends.
  ~Pty();

  int master_fd() const noexcept { return master_.get(); }
  const std::string& slave_path() const noexcept { return slave_path_; }
  const std::string& link() const noexcept { return link_; }

 private:
  UniqueFd master_;
  UniqueFd slave_hold_;
  std::string slave_path_;
  std::string link_;
};

/// A thread that blocks in poll() on a file descriptor and hands what it reads to another
/// thread: after each read (and once when the descriptor fails) it calls 'notify', which in a
/// component sets a GuardCondition registered with the executor; the component's callback then
/// take()s the bytes. Stopped through an eventfd, never by polling.
class FdReader {
 public:
  using Clock = std::chrono::steady_clock;

  /// What arrived since the last take().
  struct Batch {
    std::vector<uint8_t> bytes;
    Clock::time_point first_arrival{};  ///< steady time of the first read in this batch
    Clock::time_point last_arrival{};
    bool failed = false;                ///< the descriptor hung up or failed; the thread ended
    std::string error;                  ///< why it failed
    uint64_t dropped_bytes = 0;         ///< lost because the consumer fell behind
  };

  /// Starts reading 'fd' (not owned; it must outlive this object). Keeps at most
  /// 'max_buffered' unread bytes (the oldest are dropped and counted beyond that).
  /// Throws core::DeviceError if the thread's eventfd cannot be made.
  FdReader(int fd, std::function<void()> notify, size_t max_buffered = 1 << 16);
  FdReader(const FdReader&) = delete;
  FdReader& operator=(const FdReader&) = delete;
  /// Stops and joins the thread.
  ~FdReader();

  /// Moves everything received so far into 'out' (its previous bytes are replaced).
  void take(Batch& out);

 private:
  void run();

  int fd_;
  std::function<void()> notify_;
  size_t max_buffered_;
  UniqueFd stop_fd_;
  std::mutex mutex_;
  Batch pending_;
  std::thread thread_;
};

}  // namespace airpath::kobuki

#endif  // AIRPATH_KOBUKI__SERIAL_PORT_HPP_
