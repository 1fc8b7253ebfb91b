// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_MOCAP__UDP_HPP_
#define AIRPATH_MOCAP__UDP_HPP_

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

/// UDP/IPv4 sockets and a receive thread for the NatNet client and the simulated server.
namespace airpath::mocap {

/// An IPv4 address and port, host byte order.
struct Ipv4Endpoint {
  uint32_t address = 0;
  uint16_t port = 0;
  bool operator==(const Ipv4Endpoint&) const = default;
  std::string to_string() const;  ///< "127.0.0.1:1510"
};

/// Parses dotted-quad "a.b.c.d" (no host names: the mocap network is configured by address).
std::optional<uint32_t> parse_ipv4(std::string_view text);
std::string ipv4_to_string(uint32_t address);
inline bool is_multicast(uint32_t address) {
  return (address >> 28) == 0xE;
}  // 224.0.0.0/4
inline bool is_loopback(uint32_t address) {
  return (address >> 24) == 127;
}

/// An owned UDP socket. Errors throw std::system_error with the call and the address.
class UdpSocket {
 public:
  UdpSocket() = default;
  /// A socket bound to 'local' (port 0: any). 'reuse' sets SO_REUSEADDR (several NatNet clients
  /// on one host share the data port).
  static UdpSocket bind(const Ipv4Endpoint& local, bool reuse = false);
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&& o) noexcept;
  ~UdpSocket();

  int fd() const noexcept { return fd_; }
  explicit operator bool() const noexcept { return fd_ >= 0; }
  Ipv4Endpoint local() const;

  /// Joins 'group' on the local interface 'interface' (not INADDR_ANY: on multi-homed hosts
  /// the join must name the NIC, natnet.md §8).
  void join_multicast(uint32_t group, uint32_t interface);
  /// Sends multicast through 'interface' with 'ttl' (loopback delivery on).
  void set_multicast_sender(uint32_t interface, int ttl);
  /// Requests an 'bytes' receive buffer (frames above ~1472 B are fragmented); returns what the
  /// kernel granted.
  int set_receive_buffer(int bytes);

  /// Sends one datagram; returns false (with errno kept) on a transient error such as
  /// ECONNREFUSED or ENOBUFS, throws on a programming error (EBADF, EINVAL, EMSGSIZE).
  bool send_to(std::span<const uint8_t> bytes, const Ipv4Endpoint& to);

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

/// One received datagram.
struct Datagram {
  std::vector<uint8_t> bytes;
  Ipv4Endpoint from;
  size_t socket = 0;       ///< index of the receiving socket in the receiver's list
  int64_t arrival_ns = 0;  ///< from the receiver's clock function, taken right after recv
};

/// A thread blocking in poll() on a few sockets that queues every datagram and calls
/// 'notify' after each burst (the component sets a GuardCondition its executor waits on).
///
/// The queue is the only shared state; drain() swaps it out. stop() wakes the thread through
/// an eventfd and joins it. At most 'capacity' datagrams wait; newer ones are dropped and
/// counted (the consumer is the one that fell behind, and fresh frames keep coming).
class DatagramReceiver {
 public:
  DatagramReceiver(std::vector<int> fds, std::function<int64_t()> clock_ns,
                   std::function<void()> notify, size_t capacity = 4096);
  DatagramReceiver(const DatagramReceiver&) = delete;
  DatagramReceiver& operator=(const DatagramReceiver&) = delete;
  ~DatagramReceiver();

  void start();
  /// Stops and joins the thread; idempotent.
  void stop() noexcept;
  /// Moves the queued datagrams into 'out' (cleared first).
  void drain(std::vector<Datagram>& out);
  /// Datagrams dropped because the queue was full.
  uint64_t overflows() const;
  /// recv errors other than EINTR/EAGAIN, and failed notifications.
  uint64_t receive_errors() const;

 private:
  void run();

  std::vector<int> fds_;
  std::function<int64_t()> clock_ns_;
  std::function<void()> notify_;
  size_t capacity_;
  int wake_fd_ = -1;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<Datagram> queue_;
  uint64_t overflows_ = 0;
  uint64_t receive_errors_ = 0;
};

}  // namespace airpath::mocap

#endif  // AIRPATH_MOCAP__UDP_HPP_
