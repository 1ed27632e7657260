// udp_floor: what the kernel and scheduler alone allow for flocktrack's lock-step
// message pattern on this machine, with no middleware at all.
//
//   udp_floor [N=120] [K=6] [ROUNDS=1000] [PORT=23000]
//
// (The team's shared tool, built here by CMake as bench target udp_floor so
// that bench/distributed can print every rate as a fraction of this floor;
// the one change: the base port is an argument, so a run can keep clear of
// the DDS domains other tests use.)
//
// One world process and N agent processes (fork), plain UDP on 127.0.0.1 only
// (ports PORT..PORT+N). Per round: the world sends one datagram to each
// agent; an agent that has its datagram sends one to each of its K ring
// neighbours, waits for the K it expects, then sends one to the world; the
// world waits for all N. Prints rounds/s. K = N - 2 approximates all-to-all.
// No loss handling: on loopback with 1 MiB receive buffers none is expected;
// if a run hangs, a datagram was dropped: rerun it.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {
struct Msg {
  int kind, from, round;
  double q[3], p[3];
};
enum Kind { kBody = 0, kState = 1, kControl = 2 };

sockaddr_in loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

int bound_socket(int port) {
  int s = socket(AF_INET, SOCK_DGRAM, 0);
  int big = 1 << 20;
  setsockopt(s, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  sockaddr_in a = loopback(port);
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    perror("bind");
    std::exit(1);
  }
  return s;
}

void send_to(int s, const Msg& m, const sockaddr_in& a) {
  sendto(s, &m, sizeof m, 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
}

void agent(int i, int n, int k, int rounds, int base_port) {
  const int s = bound_socket(base_port + 1 + i);
  const sockaddr_in world = loopback(base_port);
  std::vector<sockaddr_in> ring;
  for (int d = 1; d <= k / 2; ++d) {
    ring.push_back(loopback(base_port + 1 + (i + d) % n));
    ring.push_back(loopback(base_port + 1 + (i - d + n) % n));
  }
  std::vector<int> early(rounds + 1, 0);  // neighbour states that arrived before our body
  for (int r = 0; r < rounds; ++r) {
    bool body = false;
    int got = early[r];
    while (!body || got < static_cast<int>(ring.size())) {
      Msg m;
      if (recv(s, &m, sizeof m, 0) <= 0) continue;
      if (m.kind == kBody) {
        body = true;
        for (const auto& a : ring) send_to(s, Msg{kState, i, r, {}, {}}, a);
      } else if (m.round == r) {
        ++got;
      } else if (m.round > r && m.round <= rounds) {
        ++early[m.round];
      }
    }
    send_to(s, Msg{kControl, i, r, {}, {}}, world);
  }
  _exit(0);
}
}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 120;
  const int k = argc > 2 ? std::atoi(argv[2]) : 6;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 1000;
  const int base_port = argc > 4 ? std::atoi(argv[4]) : 23000;
  if (n < 1 || k < 0 || k > n - 1 || rounds < 1 || base_port < 1024 || base_port + n > 65535) {
    std::fprintf(stderr, "udp_floor: bad arguments (N >= 1, 0 <= K < N, ROUNDS >= 1, 1024 <= PORT, PORT + N <= 65535)\n");
    return 2;
  }
  const int ws = bound_socket(base_port);
  std::vector<pid_t> children;
  for (int i = 0; i < n; ++i) {
    const pid_t pid = fork();
    if (pid == 0) agent(i, n, k, rounds, base_port);
    children.push_back(pid);
  }
  usleep(200000);
  std::vector<sockaddr_in> agents;
  for (int i = 0; i < n; ++i) agents.push_back(loopback(base_port + 1 + i));
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < rounds; ++r) {
    for (const auto& a : agents) send_to(ws, Msg{kBody, -1, r, {}, {}}, a);
    for (int got = 0; got < n;) {
      Msg m;
      if (recv(ws, &m, sizeof m, 0) > 0 && m.kind == kControl && m.round == r) ++got;
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (pid_t p : children) waitpid(p, nullptr, 0);
  std::printf("n=%d k=%d rounds=%d: %.1f rounds/s (%.3f ms/round)\n", n, k, rounds, rounds / s, 1000 * s / rounds);
}
