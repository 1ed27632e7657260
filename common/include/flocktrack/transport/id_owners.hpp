// Which participant holds each agent id. The id inside a sample proves
// nothing (any process on the domain can write any id): the world gives an
// id to the participant whose join request it answered and takes that id's
// controls only from it; it sends the table to the agents as a Roster, and
// an agent takes id j's state only from j's participant. Pure: no transport.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "flocktrack/transport/messages.hpp"

namespace flocktrack::transport {

enum class Ownership {
  Owner,     // the sender holds the id
  Impostor,  // the id is another participant's
  Unknown,   // the id is not given (yet), or the sender could not be told
};

class IdOwners {
 public:
  // Throws std::invalid_argument for a negative id or an all-zero key.
  void assign(int id, const ParticipantKey& owner);
  Ownership check(int id, const ParticipantKey& sender) const;
  // Why `sender` may not be given an id, or "" if it may: one id per
  // participant, and only to a participant the transport could tell.
  std::string refusal(const ParticipantKey& sender) const;
  // Ids 0 .. size() - 1 have a place (some may not be given).
  int size() const { return static_cast<int>(owners_.size()); }

  // `revoked` ids (agents the world dropped) go out as not given: their
  // agents learn from the roster that the world took the id back.
  Roster to_roster(std::uint64_t run_id, std::span<const int> revoked = {}) const;
  // Throws std::invalid_argument unless participants is a whole number of
  // keys, at most max_ids of them (a world cannot give more ids than agents).
  static IdOwners from_roster(const Roster& roster, int max_ids);

 private:
  std::vector<ParticipantKey> owners_;  // by id; all zero: not given
  std::map<ParticipantKey, int> ids_;   // by owner
};

// "0123456789ab..." (24 hex digits), for logs.
std::string key_text(const ParticipantKey& key);

}  // namespace flocktrack::transport
