// The world's half of the identity checks (id_owners.hpp), shared by the
// lock-step and the real-time world: joins taken with their senders, a join
// refused to a participant that holds an id already (or that the transport
// cannot tell), and controls from a participant that does not hold their id
// counted and logged once per sender.
#pragma once

#include <spdlog/spdlog.h>

#include <cstdint>
#include <set>
#include <vector>

#include "flocktrack/transport/id_owners.hpp"
#include "flocktrack/transport/participant.hpp"

namespace flocktrack::world {

// Takes the join requests that arrived and calls admit(request, sender) for each.
template <class Admit>
void take_joins(transport::Reader<transport::JoinRequest>& reader, Admit admit) {
  std::vector<transport::JoinRequest> joins;
  std::vector<transport::ParticipantKey> senders;
  reader.take(joins, &senders);
  for (std::size_t i = 0; i < joins.size(); ++i) admit(joins[i], senders[i]);
}

// True (and logged once per token, which joins `refused`) when `sender` may
// not be given an id.
inline bool join_refused(const transport::IdOwners& owners, std::set<std::uint64_t>& refused,
                         const transport::JoinRequest& j, const transport::ParticipantKey& sender) {
  const std::string why = owners.refusal(sender);
  if (why.empty()) return false;
  if (refused.insert(j.token).second)
    spdlog::warn("world: refused a join request from pid {} on {}: {}", j.pid, j.host, why);
  return true;
}

// Controls for an id another participant holds.
class ImpostorControls {
 public:
  void reject(const transport::Control& c, const transport::ParticipantKey& sender) {
    ++count_;
    if (senders_.insert(sender).second)
      spdlog::warn("world: rejected a control for id {} (step {}) from participant {}, which does not hold that id; "
                   "further ones from it are counted only",
                   c.id, c.step, transport::key_text(sender));
  }
  std::int64_t count() const { return count_; }

 private:
  std::int64_t count_ = 0;
  std::set<transport::ParticipantKey> senders_;
};

}  // namespace flocktrack::world
