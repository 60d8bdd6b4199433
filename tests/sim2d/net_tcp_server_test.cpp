// The non-blocking TCP server and the control session, with real sockets on
// loopback: line splitting, ERR replies, a client vanishing mid-line, an
// overlong line, several clients, port in use.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "projection/core/error.h"
#include "sim2d/net/control_session.h"
#include "sim2d/net/tcp_server.h"

namespace dome::sim::net {
namespace {

int connect_to(uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  timeval tv{0, 20000};  // reads wait at most 20 ms
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}

void send_all(int fd, const std::string& s) {
  size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::send(fd, s.data() + off, s.size() - off, MSG_NOSIGNAL);
    ASSERT_GT(n, 0);
    off += static_cast<size_t>(n);
  }
}

// Polls the session until `done` holds or 2 s pass.
template <class Done>
void pump(ControlSession* s, Done done, int* fd_to_read = nullptr, std::string* got = nullptr) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  char buf[4096];
  while (!done() && std::chrono::steady_clock::now() < end) {
    s->poll(0);
    if (fd_to_read) {
      const ssize_t n = ::recv(*fd_to_read, buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) got->append(buf, static_cast<size_t>(n));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(TcpServer, AppliesGoodLinesAnswersBadOnesAndKeepsTheConnection) {
  ControlSession s;
  int fd = connect_to(s.server().port());
  ASSERT_GE(fd, 0);
  // Lines split across sends, several in one send, CRLF.
  send_all(fd, "DRIVE {Left 0.5} {Ri");
  pump(&s, [&] { return s.server().client_count() == 1; });
  send_all(fd, "ght 0.25}\r\nbogus\nCMD {Name FORWARD}\n");
  std::string got;
  pump(
      &s, [&] { return s.applied_total() == 2 && count(got, "\n") >= 2; }, &fd, &got);
  EXPECT_EQ(s.applied_total(), 2u);
  EXPECT_EQ(count(got, "ERR {Reason unknown message 'bogus'"), 1u) << got;
  EXPECT_EQ(count(got, "STA {Time 0} {State q0} {Control 25,25}"), 1u) << got;
  EXPECT_DOUBLE_EQ(s.signal().left, 25);  // the CMD came last
  send_all(fd, "DRIVE {Left -0.5} {Right 1}\n");
  pump(&s, [&] { return s.applied_total() == 3; });
  EXPECT_DOUBLE_EQ(s.signal().left, -50);
  EXPECT_DOUBLE_EQ(s.signal().right, 100);
  EXPECT_EQ(s.server().client_count(), 1u);
  EXPECT_EQ(s.server().stats().bad_lines, 1u);
  ::close(fd);
}

TEST(TcpServer, ClientVanishingMidLineLosesOnlyThatLine) {
  ControlSession s;
  const int keep = connect_to(s.server().port());
  int gone = connect_to(s.server().port());
  send_all(gone, "DRIVE {Left 0.1} {Right 0.1}\nDRIVE {Left 0.9} {Ri");
  pump(&s, [&] { return s.applied_total() == 1; });
  linger hard{1, 0};  // reset, not an orderly close
  ::setsockopt(gone, SOL_SOCKET, SO_LINGER, &hard, sizeof hard);
  ::close(gone);
  pump(&s, [&] { return s.server().client_count() == 1; });
  EXPECT_EQ(s.server().client_count(), 1u);
  EXPECT_EQ(s.server().stats().partial_lines_lost, 1u);
  EXPECT_DOUBLE_EQ(s.signal().left, 10);  // the half line was not applied
  send_all(keep, "DRIVE {Left 0.3} {Right 0.3}\n");
  pump(&s, [&] { return s.applied_total() == 2; });
  EXPECT_DOUBLE_EQ(s.signal().left, 30);
  ::close(keep);
}

TEST(TcpServer, LineLongerThan64KiBGetsOneErrAndIsSkipped) {
  ControlSession s;
  int fd = connect_to(s.server().port());
  std::string huge = "DRIVE {Left 0.1} {Right 0.1} {Pad " + std::string(200 * 1024, 'x') + "}\n";
  std::thread sender([&] { send_all(fd, huge + "DRIVE {Left 0.7} {Right 0.7}\n"); });
  std::string got;
  pump(
      &s, [&] { return s.applied_total() == 1; }, &fd, &got);
  sender.join();
  pump(
      &s, [&] { return count(got, "\n") >= 1; }, &fd, &got);
  EXPECT_EQ(count(got, "ERR {Reason line longer than 65536 bytes}"), 1u) << got.substr(0, 200);
  EXPECT_EQ(s.server().stats().overlong_lines, 1u);
  EXPECT_EQ(s.applied_total(), 1u);
  EXPECT_DOUBLE_EQ(s.signal().left, 70);
  EXPECT_EQ(s.server().client_count(), 1u);
  ::close(fd);
}

TEST(TcpServer, ALineOfExactly64KiBIsParsed) {
  ControlSession s;
  int fd = connect_to(s.server().port());
  std::string line = "DRIVE {Left 0.2} {Right 0.2} {Pad ";
  line += std::string(65536 - line.size() - 1, 'y') + "}";
  ASSERT_EQ(line.size(), 65536u);
  std::thread sender([&] { send_all(fd, line + "\n"); });
  pump(&s, [&] { return s.applied_total() == 1; });
  sender.join();
  EXPECT_EQ(s.applied_total(), 1u);
  EXPECT_EQ(s.server().stats().overlong_lines, 0u);
  ::close(fd);
}

TEST(TcpServer, SenAtTheConfiguredRateToEveryClient) {
  ControlSessionOptions o;
  o.sen_rate_hz = 5;
  ControlSession s(o);
  int a = connect_to(s.server().port());
  int b = connect_to(s.server().port());
  pump(&s, [&] { return s.server().client_count() == 2; });
  for (int i = 0; i <= 100; ++i) s.publish(i * 0.01, 1, 2, 0.5);  // 1 s of 100 Hz ticks
  s.touch(1.0, 1.5, 2.5, "wall");
  std::string ga, gb;
  pump(
      &s, [&] { return count(ga, "TOUCH") == 1; }, &a, &ga);
  pump(
      &s, [&] { return count(gb, "TOUCH") == 1; }, &b, &gb);
  EXPECT_EQ(count(ga, "SEN {"), 6u);  // t = 0, 0.2, ..., 1.0
  EXPECT_EQ(count(gb, "SEN {"), 6u);
  EXPECT_EQ(count(ga, "STA {"), 6u);
  EXPECT_EQ(count(ga, "{Location 1,2,0} {Orientation 0,0,0.5}"), 6u);
  EXPECT_EQ(count(gb, "TOUCH {Time 1} {Location 1.5,2.5} {Object wall}"), 1u);
  ::close(a);
  ::close(b);
}

TEST(TcpServer, ResetIsHandedToTheLoop) {
  ControlSession s;
  int fd = connect_to(s.server().port());
  send_all(fd, "CMD {Name FORWARD}\nRESET {Start north}\n");
  pump(&s, [&] { return s.applied_total() == 2; });
  const auto r = s.take_reset();
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, "north");
  EXPECT_FALSE(s.take_reset());
  EXPECT_DOUBLE_EQ(s.signal().left, 0);
  EXPECT_EQ(s.take_commands().size(), 1u);
  ::close(fd);
}

// Polls the server until `done` holds or 2 s pass.
template <class Done>
void pump_server(TcpServer* server, Done done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  std::vector<Received> got;
  while (!done() && std::chrono::steady_clock::now() < end) {
    server->poll(&got);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// What the server sent `fd` within 0.5 s, up to its close.
std::string read_until_closed(int fd) {
  std::string got;
  char buf[512];
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (std::chrono::steady_clock::now() < end) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n == 0) break;
    if (n > 0) got.append(buf, static_cast<size_t>(n));
  }
  return got;
}

TEST(TcpServer, OneAddressCannotTakeMoreThanItsShare) {
  TcpServerOptions o;
  o.max_clients_per_address = 2;
  TcpServer server(o);
  const int a = connect_to(server.port()), b = connect_to(server.port());
  pump_server(&server, [&] { return server.client_count() == 2; });
  const int c = connect_to(server.port());
  pump_server(&server, [&] { return server.stats().dropped == 1; });
  EXPECT_EQ(server.client_count(), 2u);
  EXPECT_NE(read_until_closed(c).find("ERR"), std::string::npos);
  for (int fd : {a, b, c}) ::close(fd);
}

TEST(TcpServer, SilentConnectionsCannotLockANewcomerOut) {
  // 70 idle connections once locked every newcomer out: the server was full.
  TcpServerOptions o;
  o.max_clients = 3;
  o.evict_silent_after_s = 0.5;
  TcpServer server(o);
  std::vector<int> fds;
  for (int i = 0; i < 3; ++i) fds.push_back(connect_to(server.port()));
  pump_server(&server, [&] { return server.client_count() == 3; });
  // All silent for 0.6 s, but fds[1] and fds[2] spoke after fds[0] connected.
  send_all(fds[1], "DRIVE {Left 0} {Right 0}\n");
  send_all(fds[2], "DRIVE {Left 0} {Right 0}\n");
  pump_server(&server, [&] { return server.stats().good_lines == 2; });
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  fds.push_back(connect_to(server.port()));
  pump_server(&server, [&] { return server.stats().accepted == 4; });
  EXPECT_EQ(server.stats().accepted, 4u);
  EXPECT_EQ(server.stats().evicted_silent, 1u);
  EXPECT_NE(read_until_closed(fds[0]).find("ERR"), std::string::npos);  // the longest silent went
  EXPECT_EQ(server.client_count(), 3u);
  // Full again, everyone has just spoken: the next is refused.
  for (int k = 1; k < 4; ++k) send_all(fds[static_cast<size_t>(k)], "DRIVE {Left 0} {Right 0}\n");
  pump_server(&server, [&] { return server.stats().good_lines == 5; });
  fds.push_back(connect_to(server.port()));
  pump_server(&server, [&] { return server.stats().dropped == 2; });
  EXPECT_NE(read_until_closed(fds.back()).find("too many clients"), std::string::npos);
  EXPECT_EQ(server.stats().evicted_silent, 1u);
  for (int fd : fds) ::close(fd);
}

TEST(TcpServer, AnIdleTimeoutClosesSilentClients) {
  TcpServerOptions o;
  o.idle_timeout_s = 0.05;
  TcpServer server(o);
  const int fd = connect_to(server.port());
  pump_server(&server, [&] { return server.stats().accepted == 1; });
  pump_server(&server, [&] { return server.client_count() == 0; });
  EXPECT_EQ(server.client_count(), 0u);
  EXPECT_NE(read_until_closed(fd).find("idle"), std::string::npos);
  ::close(fd);
  o.idle_timeout_s = std::nan("");
  EXPECT_THROW(TcpServer{o}, InputError);
}

TEST(TcpServer, PortInUseIsReportedClearly) {
  TcpServer first;
  TcpServerOptions o;
  o.port = first.port();
  try {
    TcpServer second(o);
    FAIL() << "a second server on the same port";
  } catch (const PortInUseError& e) {
    EXPECT_NE(std::string(e.what()).find("port " + std::to_string(first.port()) + " on 127.0.0.1 is in use"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dome::sim::net
