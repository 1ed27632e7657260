#include "flocktrack/transport/domain_ports.hpp"

#include <stdexcept>

namespace flocktrack::transport::domain_ports {

std::string index_count_error(int count) {
  if (count <= kMaxIndices) return {};
  const long top = kPortBase + kUnicastUserOffset + long{kParticipantGain} * (count - 1);
  return std::to_string(count) + " participant indices do not fit in one DDS domain's ports (at most " +
         std::to_string(kMaxIndices) + "): index " + std::to_string(count - 1) + " would use port offset " +
         std::to_string(top - kPortBase) + " of the domain's " + std::to_string(kDomainGain);
}

std::string plan_error(int domain, int max_participants) {
  const DomainRange range = valid_domain_range();
  const std::string values =
      "DDS domain id " + std::to_string(domain) + " with max participants " + std::to_string(max_participants);
  if (max_participants < 1) return values + ": max participants must be at least 1";
  if (max_participants > kMaxParticipants)
    return values + ": max participants must be at most " + std::to_string(kMaxParticipants) + " (its " +
           std::to_string(index_count(max_participants)) + " participant indices would overlap the next domain's " +
           "ports: port = 7400 + 700*domain + 11 + 2*index)";
  if (domain < range.first || domain > range.last) {
    const long first = kPortBase + long{kDomainGain} * domain;
    return values + ": domain id must be " + std::to_string(range.first) + ".." + std::to_string(range.last) +
           " (its ports " + std::to_string(first) + ".." + std::to_string(first + kDomainGain - 1) +
           (domain < range.first ? " are not valid)" : " would pass 65535)");
  }
  return {};
}

void check_plan(int domain, int max_participants) {
  if (std::string e = plan_error(domain, max_participants); !e.empty()) throw std::invalid_argument(e);
}

}  // namespace flocktrack::transport::domain_ports
