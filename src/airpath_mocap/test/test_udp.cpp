// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "airpath_mocap/udp.hpp"
#include "mocap_test_util.hpp"

namespace mocap = airpath::mocap;

namespace {

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Counts notifications; wait_for() blocks until 'n' arrived (or a generous bound passed).
struct Notifications {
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

}  // namespace

TEST(Ipv4, parses_dotted_quads_only) {
  EXPECT_EQ(mocap::parse_ipv4("127.0.0.1"), 0x7F000001u);
  EXPECT_EQ(mocap::parse_ipv4("239.255.42.99"), 0xEFFF2A63u);
  for (const char* bad :
       {"", "1.2.3", "1.2.3.4.5", "256.0.0.1", "a.b.c.d", "1..2.3", " 1.2.3.4", "localhost"}) {
    EXPECT_FALSE(mocap::parse_ipv4(bad).has_value()) << bad;
  }
  EXPECT_TRUE(mocap::is_multicast(0xEFFF2A63u));
  EXPECT_FALSE(mocap::is_multicast(0x7F000001u));
  EXPECT_EQ(mocap::ipv4_to_string(0xEFFF2A63u), "239.255.42.99");
}

// The receive thread queues datagrams from several sockets, notifies, and stops cleanly.
TEST(DatagramReceiver, queues_datagrams_from_every_socket_and_stops) {
  const uint32_t lo = *mocap::parse_ipv4(mocap::test::test_loopback_address());
  mocap::UdpSocket a = mocap::UdpSocket::bind({lo, 0});
  mocap::UdpSocket b = mocap::UdpSocket::bind({lo, 0});
  mocap::UdpSocket sender = mocap::UdpSocket::bind({lo, 0});
  Notifications n;
  mocap::DatagramReceiver rx({a.fd(), b.fd()}, now_ns, [&] { n.notify(); });
  rx.start();
  const std::vector<uint8_t> one{1, 2, 3};
  const std::vector<uint8_t> two{4, 5};
  ASSERT_TRUE(sender.send_to(one, a.local()));
  ASSERT_TRUE(n.wait_for(1));
  ASSERT_TRUE(sender.send_to(two, b.local()));
  ASSERT_TRUE(n.wait_for(2));
  std::vector<mocap::Datagram> got;
  rx.drain(got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].bytes, one);
  EXPECT_EQ(got[0].socket, 0u);
  EXPECT_EQ(got[1].bytes, two);
  EXPECT_EQ(got[1].socket, 1u);
  EXPECT_EQ(got[0].from, sender.local());
  EXPECT_GT(got[0].arrival_ns, 0);
  rx.stop();
  rx.stop();  // idempotent
  rx.drain(got);
  EXPECT_TRUE(got.empty());
}

TEST(DatagramReceiver, drops_and_counts_what_does_not_fit_the_queue) {
  const uint32_t lo = *mocap::parse_ipv4(mocap::test::test_loopback_address(1));
  mocap::UdpSocket a = mocap::UdpSocket::bind({lo, 0});
  mocap::UdpSocket sender = mocap::UdpSocket::bind({lo, 0});
  // Five datagrams wait in the socket before the thread starts: it reads them in one burst
  // into a queue of two, then notifies once.
  for (uint8_t i = 0; i < 5; ++i) {
    ASSERT_TRUE(sender.send_to(std::vector<uint8_t>{i}, a.local()));
  }
  Notifications n;
  mocap::DatagramReceiver rx(
      {a.fd()}, now_ns, [&] { n.notify(); }, 2);
  rx.start();
  ASSERT_TRUE(n.wait_for(1));
  EXPECT_EQ(rx.overflows(), 3u);
  std::vector<mocap::Datagram> got;
  rx.drain(got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].bytes, std::vector<uint8_t>{0});  // the oldest are kept
}

TEST(UdpSocket, multicast_on_the_loopback_interface_reaches_a_joined_socket) {
  const uint32_t lo = 0x7F000001;
  const uint32_t group = *mocap::parse_ipv4("239.255.42.99");
  const auto port = static_cast<uint16_t>(30000 + getpid() % 20000);
  mocap::UdpSocket rx = mocap::UdpSocket::bind({group, port}, true);
  rx.join_multicast(group, lo);
  mocap::UdpSocket tx = mocap::UdpSocket::bind({lo, 0});
  tx.set_multicast_sender(lo, 0);  // TTL 0: never leaves this host
  Notifications n;
  mocap::DatagramReceiver r({rx.fd()}, now_ns, [&] { n.notify(); });
  r.start();
  ASSERT_TRUE(tx.send_to(std::vector<uint8_t>{42}, {group, port}));
  ASSERT_TRUE(n.wait_for(1));
  std::vector<mocap::Datagram> got;
  r.drain(got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].bytes, std::vector<uint8_t>{42});
}

TEST(UdpSocket, binding_a_port_in_use_fails_with_a_clear_error) {
  const uint32_t lo = *mocap::parse_ipv4(mocap::test::test_loopback_address(2));
  mocap::UdpSocket first = mocap::UdpSocket::bind({lo, 0});
  try {
    (void)mocap::UdpSocket::bind(first.local());
    FAIL() << "second bind succeeded";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find(first.local().to_string()), std::string::npos) << e.what();
  }
}
