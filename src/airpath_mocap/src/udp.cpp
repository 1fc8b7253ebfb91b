// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_mocap/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <system_error>
#include <utility>

namespace airpath::mocap {
namespace {

sockaddr_in to_sockaddr(const Ipv4Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

}  // namespace

std::string ipv4_to_string(uint32_t a) {
  return std::to_string(a >> 24) + "." + std::to_string((a >> 16) & 0xFF) + "." +
         std::to_string((a >> 8) & 0xFF) + "." + std::to_string(a & 0xFF);
}

std::string Ipv4Endpoint::to_string() const {
  return ipv4_to_string(address) + ":" + std::to_string(port);
}

std::optional<uint32_t> parse_ipv4(std::string_view text) {
  uint32_t out = 0;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  for (int i = 0; i < 4; ++i) {
    unsigned value = 0;
    const auto res = std::from_chars(p, end, value);
    if (res.ec != std::errc() || value > 255 || res.ptr == p || res.ptr - p > 3) {
      return std::nullopt;
    }
    out = (out << 8) | value;
    p = res.ptr;
    if (i < 3) {
      if (p == end || *p != '.') {
        return std::nullopt;
      }
      ++p;
    }
  }
  if (p != end) {
    return std::nullopt;
  }
  return out;
}

UdpSocket UdpSocket::bind(const Ipv4Endpoint& local, bool reuse) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    throw_errno("socket(AF_INET, SOCK_DGRAM)");
  }
  UdpSocket s(fd);
  if (reuse) {
    const int one = 1;
    if (::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) != 0) {
      throw_errno("setsockopt(SO_REUSEADDR)");
    }
  }
  const sockaddr_in a = to_sockaddr(local);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    throw_errno("bind(" + local.to_string() + ")");
  }
  return s;
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) {
      ::close(fd_);
    }
    fd_ = std::exchange(o.fd_, -1);
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

Ipv4Endpoint UdpSocket::local() const {
  sockaddr_in a{};
  socklen_t len = sizeof(a);
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    throw_errno("getsockname");
  }
  return {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

void UdpSocket::join_multicast(uint32_t group, uint32_t interface) {
  ip_mreq m{};
  m.imr_multiaddr.s_addr = htonl(group);
  m.imr_interface.s_addr = htonl(interface);
  if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof(m)) != 0) {
    throw_errno("join multicast group " + ipv4_to_string(group) + " on interface " +
                ipv4_to_string(interface));
  }
}

void UdpSocket::set_multicast_sender(uint32_t interface, int ttl) {
  in_addr a{};
  a.s_addr = htonl(interface);
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &a, sizeof(a)) != 0) {
    throw_errno("setsockopt(IP_MULTICAST_IF " + ipv4_to_string(interface) + ")");
  }
  const unsigned char t = static_cast<unsigned char>(ttl);
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &t, sizeof(t)) != 0) {
    throw_errno("setsockopt(IP_MULTICAST_TTL)");
  }
  const unsigned char loop = 1;
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop)) != 0) {
    throw_errno("setsockopt(IP_MULTICAST_LOOP)");
  }
}

int UdpSocket::set_receive_buffer(int bytes) {
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof(bytes)) != 0) {
    throw_errno("setsockopt(SO_RCVBUF)");
  }
  int granted = 0;
  socklen_t len = sizeof(granted);
  if (::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &granted, &len) != 0) {
    throw_errno("getsockopt(SO_RCVBUF)");
  }
  return granted;
}

bool UdpSocket::send_to(std::span<const uint8_t> bytes, const Ipv4Endpoint& to) {
  const sockaddr_in a = to_sockaddr(to);
  for (;;) {
    const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                               reinterpret_cast<const sockaddr*>(&a), sizeof(a));
    if (n >= 0) {
      return true;
    }
    if (errno == EINTR) {
      continue;
    }
    if (errno == EBADF || errno == EINVAL || errno == EMSGSIZE || errno == ENOTSOCK ||
        errno == EFAULT) {
      throw_errno("sendto(" + to.to_string() + ")");
    }
    return false;  // ECONNREFUSED, ENOBUFS, EAGAIN, ENETUNREACH, EHOSTUNREACH: try next time
  }
}

DatagramReceiver::DatagramReceiver(std::vector<int> fds, std::function<int64_t()> clock_ns,
                                   std::function<void()> notify, size_t capacity)
: fds_(std::move(fds)),
  clock_ns_(std::move(clock_ns)),
  notify_(std::move(notify)),
  capacity_(capacity) {
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) {
    throw_errno("eventfd");
  }
}

DatagramReceiver::~DatagramReceiver() {
  stop();
  ::close(wake_fd_);
}

void DatagramReceiver::start() {
  if (!thread_.joinable()) {
    thread_ = std::thread([this] { run(); });
  }
}

void DatagramReceiver::stop() noexcept {
  if (!thread_.joinable()) {
    return;
  }
  const uint64_t one = 1;
  // A full eventfd counter still leaves it readable, so a failed write cannot lose the wake-up.
  (void)!::write(wake_fd_, &one, sizeof(one));
  thread_.join();
  uint64_t drained = 0;
  (void)!::read(wake_fd_, &drained, sizeof(drained));
}

void DatagramReceiver::drain(std::vector<Datagram>& out) {
  out.clear();
  std::lock_guard lock(mutex_);
  out.swap(queue_);
}

uint64_t DatagramReceiver::overflows() const {
  std::lock_guard lock(mutex_);
  return overflows_;
}

uint64_t DatagramReceiver::receive_errors() const {
  std::lock_guard lock(mutex_);
  return receive_errors_;
}

void DatagramReceiver::run() {
  std::vector<pollfd> pfds;
  for (const int fd : fds_) {
    pfds.push_back({fd, POLLIN, 0});
  }
  pfds.push_back({wake_fd_, POLLIN, 0});
  std::array<uint8_t, 65536> buf{};
  for (;;) {
    const int n = ::poll(pfds.data(), pfds.size(), -1);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      std::lock_guard lock(mutex_);
      ++receive_errors_;
      return;
    }
    if ((pfds.back().revents & POLLIN) != 0) {
      return;
    }
    bool any = false;
    for (size_t i = 0; i + 1 < pfds.size(); ++i) {
      if (pfds[i].revents == 0) {
        continue;
      }
      // Read everything that is queued on this socket now, without blocking.
      for (;;) {
        sockaddr_in from{};
        socklen_t len = sizeof(from);
        const ssize_t got = ::recvfrom(pfds[i].fd, buf.data(), buf.size(), MSG_DONTWAIT,
                                       reinterpret_cast<sockaddr*>(&from), &len);
        if (got < 0) {
          if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
            std::lock_guard lock(mutex_);
            ++receive_errors_;
          }
          break;
        }
        const int64_t t = clock_ns_();
        Datagram d;
        d.bytes.assign(buf.data(), buf.data() + got);
        d.from = {ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
        d.socket = i;
        d.arrival_ns = t;
        std::lock_guard lock(mutex_);
        if (queue_.size() >= capacity_) {
          ++overflows_;
        } else {
          queue_.push_back(std::move(d));
          any = true;
        }
      }
    }
    if (any) {
      try {
        notify_();
      } catch (...) {
        // A failing wake-up (e.g. dds_set_guardcondition) must not end the process from this
        // thread: count it; the queue keeps the data for the next successful notification.
        std::lock_guard lock(mutex_);
        ++receive_errors_;
      }
    }
  }
}

}  // namespace airpath::mocap
