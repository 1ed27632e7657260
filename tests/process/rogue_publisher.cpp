// flocktrack-rogue: a misbehaving participant for tests. Publishes
// NeighborState samples with NaN, inf and absurd values in partition "all"
// (where Single-CoM agents listen) until --seconds have passed.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <thread>

#include "flocktrack/io/cli.hpp"
#include "flocktrack/io/stop_signal.hpp"
#include "flocktrack/transport/backend.hpp"
#include "flocktrack/transport/domain_ports.hpp"

int main(int argc, char** argv) {
  using namespace flocktrack;
  io::CommandLine cl("flocktrack-rogue", "Publishes invalid NeighborState samples (a test tool).");
  cl.option("dds", "VENDOR", "DDS backend", transport::default_backend())
      .option("domain", "D", "DDS domain id, 0..82", "0")
      .option("seconds", "S", "stop after this many seconds", "60");
  std::unique_ptr<transport::Participant> participant;
  long long seconds = 0;
  try {
    if (!cl.parse(argc - 1, argv + 1)) return 0;
    seconds = cl.get_int("seconds", 1, 3600);
    const auto domains = transport::domain_ports::valid_domain_range();
    participant = transport::create_participant(
        cl.get("dds"), transport::ParticipantConfig::from_environment(
                           static_cast<int>(cl.get_int("domain", domains.first, domains.last)), "rogue", 140));
  } catch (const std::exception& e) {
    std::cerr << "flocktrack-rogue: " << e.what() << "\n";
    return 2;
  }
  const auto& stop = io::install_stop_handler();
  auto writer = participant->create_writer<transport::NeighborState>({"all"});
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  long sent = 0;
  for (std::uint32_t step = 0; !stop.load() && std::chrono::steady_clock::now() < until; ++step) {
    for (std::uint32_t k = 0; k < 300; ++k) {
      writer->write({1000, k, {nan, 0, 0}, {0, 0, 0}});
      writer->write({1001, k, {1, 2, 0}, {inf, 0, 0}});
      writer->write({1002, k, {1e300, 2, 0}, {0, 0, 0}});
      sent += 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::cout << "flocktrack-rogue: sent " << sent << " invalid samples\n";
  return 0;
}
