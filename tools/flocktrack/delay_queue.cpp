#include "delay_queue.hpp"

#include <arpa/inet.h>
#include <linux/netfilter.h>
#include <linux/netfilter/nfnetlink.h>
#include <linux/netfilter/nfnetlink_queue.h>
#include <linux/netlink.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <optional>
#include <queue>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "flocktrack/io/cli.hpp"
#include "flocktrack/transport/domain_ports.hpp"

namespace flocktrack::cli {
namespace {

using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_stop = 0;  // the holding process's own (forked) copy; set by SIGTERM
void on_term(int) { g_stop = 1; }

// One netlink message to the queue subsystem, attributes appended by add().
class Message {
 public:
  Message(std::uint16_t type, int queue_num, std::uint16_t flags) {
    buf_.resize(NLMSG_HDRLEN + NLMSG_ALIGN(sizeof(nfgenmsg)));
    auto* h = reinterpret_cast<nlmsghdr*>(buf_.data());
    h->nlmsg_type = static_cast<std::uint16_t>((NFNL_SUBSYS_QUEUE << 8) | type);
    h->nlmsg_flags = static_cast<std::uint16_t>(NLM_F_REQUEST | flags);
    auto* g = reinterpret_cast<nfgenmsg*>(buf_.data() + NLMSG_HDRLEN);
    g->nfgen_family = AF_UNSPEC;
    g->version = NFNETLINK_V0;
    g->res_id = htons(static_cast<std::uint16_t>(queue_num));
  }
  template <class T>
  Message& add(std::uint16_t type, const T& value) {
    const std::size_t at = buf_.size();
    buf_.resize(at + NLA_ALIGN(NLA_HDRLEN + sizeof(T)));
    auto* a = reinterpret_cast<nlattr*>(buf_.data() + at);
    a->nla_type = type;
    a->nla_len = static_cast<std::uint16_t>(NLA_HDRLEN + sizeof(T));
    std::memcpy(buf_.data() + at + NLA_HDRLEN, &value, sizeof(T));
    return *this;
  }
  bool send(int fd) {
    reinterpret_cast<nlmsghdr*>(buf_.data())->nlmsg_len = static_cast<std::uint32_t>(buf_.size());
    sockaddr_nl kernel{};
    kernel.nl_family = AF_NETLINK;
    return sendto(fd, buf_.data(), buf_.size(), 0, reinterpret_cast<sockaddr*>(&kernel), sizeof kernel) ==
           static_cast<ssize_t>(buf_.size());
  }

 private:
  std::vector<char> buf_;
};

// Sends a config message and waits for the kernel's ack; "" or the error.
std::string configure(int fd, Message m) {
  if (!m.send(fd)) return std::string("send: ") + std::strerror(errno);
  char buf[4096];
  const ssize_t got = recv(fd, buf, sizeof buf, 0);
  if (got < 0) return std::string("recv: ") + std::strerror(errno);
  const auto* h = reinterpret_cast<const nlmsghdr*>(buf);
  if (h->nlmsg_type == NLMSG_ERROR) {
    const auto* e = reinterpret_cast<const nlmsgerr*>(NLMSG_DATA(h));
    if (e->error != 0) return std::strerror(-e->error);
  }
  return "";
}

constexpr std::uint32_t kCopiedBytes = 64;

// The UDP destination port of an IPv4 packet's first bytes, or 0 when they
// are too short to hold it.
std::uint16_t destination_port(const unsigned char* packet, std::size_t length) {
  if (length < 1) return 0;
  const std::size_t header = static_cast<std::size_t>(packet[0] & 0x0f) * 4;
  if (header < 20 || length < header + 4) return 0;
  return static_cast<std::uint16_t>((packet[header + 2] << 8) | packet[header + 3]);
}

// What the kernel dropped instead of queueing for us: datagrams that found
// the queue full, and those whose message to our socket found it full (an
// overrun: the datagram is dropped, not held). Both are loss the user did not
// ask for. From /proc/net/netfilter/nfnetlink_queue (this namespace's):
// "queue portid total copy_mode copy_range queue_dropped user_dropped id 1".
struct KernelDrops {
  long long queue_full = -1, socket_full = -1;  // -1: not readable
};
KernelDrops kernel_drops(int queue_num) {
  std::ifstream in("/proc/net/netfilter/nfnetlink_queue");
  long long q = 0, portid = 0, total = 0, mode = 0, range = 0, queue_dropped = 0, user_dropped = 0;
  std::string rest;
  while (in >> q >> portid >> total >> mode >> range >> queue_dropped >> user_dropped && std::getline(in, rest))
    if (q == queue_num) return {queue_dropped, user_dropped};
  return {};
}

struct Held {
  Clock::time_point release;
  std::uint32_t id;  // network order, as the kernel gave it
  bool operator>(const Held& o) const { return release > o.release; }
};

// Binds the queue: the first 64 bytes of each packet (enough for any IPv4
// header and the UDP ports; the rest stays in the kernel), up to 2^16
// datagrams held. "" or what failed.
std::string bind_queue(int fd, int queue_num) {
  nfqnl_msg_config_cmd bind{};
  bind.command = NFQNL_CFG_CMD_BIND;
  bind.pf = htons(AF_INET);
  if (auto e = configure(fd, Message(NFQNL_MSG_CONFIG, queue_num, NLM_F_ACK).add(NFQA_CFG_CMD, bind)); !e.empty())
    return "binding NFQUEUE " + std::to_string(queue_num) + ": " + e;
  nfqnl_msg_config_params params{};
  params.copy_range = htonl(kCopiedBytes);
  params.copy_mode = NFQNL_COPY_PACKET;
  const std::uint32_t maxlen = htonl(1u << 16);
  if (auto e = configure(fd, Message(NFQNL_MSG_CONFIG, queue_num, NLM_F_ACK).add(NFQA_CFG_PARAMS, params)); !e.empty())
    return "NFQUEUE copy mode: " + e;
  if (auto e = configure(fd, Message(NFQNL_MSG_CONFIG, queue_num, NLM_F_ACK).add(NFQA_CFG_QUEUE_MAXLEN, maxlen));
      !e.empty())
    return "NFQUEUE length: " + e;
  return "";
}

// The datagrams held, each until its release time, and the counts.
class Holder {
 public:
  Holder(int fd, int queue_num, WallHold data, WallHold protocol)
      : fd_(fd), queue_num_(queue_num), data_(data), protocol_(protocol), random_(std::random_device{}()),
        data_ms_(spread(data)), protocol_ms_(spread(protocol)) {}

  // Lets through every datagram whose time has come.
  void release_due() {
    const auto now = Clock::now();
    while (!held_.empty() && held_.top().release <= now) {
      nfqnl_msg_verdict_hdr v{htonl(NF_ACCEPT), held_.top().id};
      Message(NFQNL_MSG_VERDICT, queue_num_, 0).add(NFQA_VERDICT_HDR, v).send(fd_);
      held_.pop();
      ++released_;
    }
  }

  // How long to wait for the kernel: until the next release, 100 ms at most.
  int poll_timeout_ms() const {
    if (held_.empty()) return 100;
    return static_cast<int>(std::clamp<long long>(
        std::chrono::ceil<std::chrono::milliseconds>(held_.top().release - Clock::now()).count(), 0, 100));
  }

  // Reads what the kernel queued and holds each datagram.
  void receive(std::vector<char>& buf) {
    const ssize_t got = recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
    if (got < 0) {
      if (errno == ENOBUFS) ++overruns_;  // the socket overflowed: the kernel dropped those datagrams (dropped_socket_full)
      return;
    }
    const auto arrived = Clock::now();
    int left = static_cast<int>(got);
    for (auto* h = reinterpret_cast<nlmsghdr*>(buf.data()); NLMSG_OK(h, left); h = NLMSG_NEXT(h, left))
      if ((h->nlmsg_type & 0xff) == NFQNL_MSG_PACKET) hold_packet(h, arrived);
  }

  void write_stats(const std::filesystem::path& stats) const {
    const KernelDrops drops = kernel_drops(queue_num_);
    std::ofstream out(stats);  // closed before _exit, which runs no destructors
    out << "wall_ms " << data_.delay_ms << "\nwall_jitter_ms " << data_.jitter_ms << "\nprotocol_wall_ms "
        << protocol_.delay_ms << "\nprotocol_wall_jitter_ms " << protocol_.jitter_ms << "\nqueued " << queued_
        << "\nqueued_protocol " << queued_protocol_ << "\nreleased " << released_ << "\nheld_at_exit "
        << held_.size() << "\nmax_held " << max_held_ << "\nsocket_overruns " << overruns_
        << "\ndropped_queue_full " << drops.queue_full << "\ndropped_socket_full " << drops.socket_full << "\n";
  }

 private:
  static std::uniform_real_distribution<double> spread(WallHold h) {
    return std::uniform_real_distribution<double>(h.delay_ms - h.jitter_ms, h.delay_ms + h.jitter_ms);
  }

  // One packet message: its packet header attribute gives the id to release,
  // its payload the destination port that picks the hold.
  void hold_packet(nlmsghdr* h, Clock::time_point arrived) {
    std::optional<std::uint32_t> id;
    std::uint16_t port = 0;
    int attr_left = static_cast<int>(h->nlmsg_len - NLMSG_HDRLEN - NLMSG_ALIGN(sizeof(nfgenmsg)));
    auto* a = reinterpret_cast<nlattr*>(static_cast<char*>(NLMSG_DATA(h)) + NLMSG_ALIGN(sizeof(nfgenmsg)));
    for (; attr_left >= static_cast<int>(NLA_HDRLEN) && a->nla_len >= NLA_HDRLEN && a->nla_len <= attr_left;
         attr_left -= NLA_ALIGN(a->nla_len),
         a = reinterpret_cast<nlattr*>(reinterpret_cast<char*>(a) + NLA_ALIGN(a->nla_len))) {
      const auto* value = reinterpret_cast<const unsigned char*>(a) + NLA_HDRLEN;
      if ((a->nla_type & NLA_TYPE_MASK) == NFQA_PACKET_HDR) {
        nfqnl_msg_packet_hdr ph;
        std::memcpy(&ph, value, sizeof ph);
        id = std::uint32_t{ph.packet_id};  // a copy: the field is packed
      } else if ((a->nla_type & NLA_TYPE_MASK) == NFQA_PAYLOAD) {
        port = destination_port(value, a->nla_len - NLA_HDRLEN);
      }
    }
    if (!id) return;
    // A port not read (never seen: the copy holds any IPv4 header) is held as data.
    const bool protocol = port != 0 && !transport::domain_ports::is_user_traffic_port(port);
    const double ms = std::max(0.0, protocol ? protocol_ms_(random_) : data_ms_(random_));
    held_.push({arrived + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms)),
                *id});
    ++queued_;
    if (protocol) ++queued_protocol_;
    max_held_ = std::max(max_held_, held_.size());
  }

  int fd_, queue_num_;
  WallHold data_, protocol_;
  std::mt19937_64 random_;
  std::uniform_real_distribution<double> data_ms_, protocol_ms_;
  std::priority_queue<Held, std::vector<Held>, std::greater<>> held_;
  std::uint64_t queued_ = 0, queued_protocol_ = 0, released_ = 0, overruns_ = 0;
  std::size_t max_held_ = 0;
};

// The holding process: never returns.
[[noreturn]] void hold_loop(int fd, int ready_fd, WallHold data, WallHold protocol, int queue_num,
                            const std::filesystem::path& stats) {
  const std::string bound = bind_queue(fd, queue_num);
  const std::string answer = bound.empty() ? "ok" : bound;
  (void)!write(ready_fd, answer.c_str(), answer.size());
  close(ready_fd);
  if (!bound.empty()) _exit(1);
  Holder holder(fd, queue_num, data, protocol);
  std::vector<char> buf(1 << 16);
  while (!g_stop) {
    holder.release_due();
    pollfd pfd{fd, POLLIN, 0};
    if (poll(&pfd, 1, holder.poll_timeout_ms()) > 0) holder.receive(buf);
  }
  holder.write_stats(stats);
  _exit(0);
}

}  // namespace

DelaySpec parse_delay(const std::string& text) {
  DelaySpec d;
  const auto comma = text.find(',');
  try {
    std::size_t used = 0;
    const std::string ms = text.substr(0, comma);
    d.delay_ms = std::stod(ms, &used);
    if (used != ms.size()) throw std::invalid_argument(ms);
    if (comma != std::string::npos) {
      const std::string j = text.substr(comma + 1);
      d.jitter_ms = std::stod(j, &used);
      if (used != j.size()) throw std::invalid_argument(j);
    }
  } catch (const std::exception&) {
    throw io::UsageError("--delay takes MS or MS,JITTER (milliseconds), got '" + text + "'");
  }
  if (!(d.delay_ms > 0.0 && d.delay_ms <= 10000.0))
    throw io::UsageError("--delay " + text + ": MS must be > 0 and <= 10000");
  if (!(d.jitter_ms >= 0.0 && d.jitter_ms <= d.delay_ms))
    throw io::UsageError("--delay " + text + ": JITTER must be 0 <= JITTER <= MS (a datagram cannot leave early)");
  return d;
}

DelayQueue start_delay_queue(WallHold data, WallHold protocol, int queue_num, const std::filesystem::path& stats) {
  const int fd = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_NETFILTER);
  if (fd < 0) throw std::runtime_error(std::string("--delay: netlink socket: ") + std::strerror(errno));
  // Each queued datagram is a message of ~150 bytes (64 of them the packet's
  // head): at n = 120, 16 MiB overran a few times a run.
  const int size = 64 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size);
  sockaddr_nl self{};
  self.nl_family = AF_NETLINK;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&self), sizeof self) != 0) {
    close(fd);
    throw std::runtime_error(std::string("--delay: netlink bind: ") + std::strerror(errno));
  }
  int ready[2];
  if (pipe(ready) != 0) {
    close(fd);
    throw std::runtime_error(std::string("--delay: pipe: ") + std::strerror(errno));
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("--delay: fork: ") + std::strerror(errno));
  if (pid == 0) {
    close(ready[0]);
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // a datagram held past the launcher is of no use
    if (getppid() != parent) _exit(1);
    // The network must not be starved by the flock it carries: at equal
    // priority with 30 busy agents on 2 cores the holder fell behind, the
    // kernel's queue (held + not yet read) filled, and it dropped 404,203
    // datagrams in one 1000-step run. Real-time priority: it runs when a
    // datagram waits and sleeps in poll() otherwise (its work is a recv and
    // a verdict per datagram).
    sched_param realtime{};
    realtime.sched_priority = 10;
    if (sched_setscheduler(0, SCHED_FIFO, &realtime) != 0) {
      const char warn[] = "flocktrack run: --delay: the holding process could not get real-time priority\n";
      (void)!write(STDERR_FILENO, warn, sizeof warn - 1);
    }
    struct sigaction sa {};
    sa.sa_handler = on_term;
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGINT, &sa, nullptr);
    hold_loop(fd, ready[1], data, protocol, queue_num, stats);
  }
  close(fd);
  close(ready[1]);
  char answer[512] = {};
  const ssize_t got = read(ready[0], answer, sizeof answer - 1);
  close(ready[0]);
  DelayQueue q{pid};
  if (got <= 0 || std::string(answer) != "ok") {
    stop_delay_queue(q);
    throw std::runtime_error("--delay: " + (got > 0 ? std::string(answer) : std::string("the holding process died")));
  }
  return q;
}

void stop_delay_queue(DelayQueue& queue) {
  if (queue.pid <= 0) return;
  kill(queue.pid, SIGTERM);
  int status = 0;
  for (int i = 0; i < 100; ++i) {
    if (waitpid(queue.pid, &status, WNOHANG) == queue.pid) {
      queue.pid = -1;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(queue.pid, SIGKILL);
  waitpid(queue.pid, &status, 0);
  queue.pid = -1;
}

}  // namespace flocktrack::cli
