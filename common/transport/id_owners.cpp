#include "flocktrack/transport/id_owners.hpp"

#include <algorithm>
#include <stdexcept>

namespace flocktrack::transport {
namespace {

bool is_zero(const ParticipantKey& k) {
  return std::all_of(k.begin(), k.end(), [](std::uint8_t b) { return b == 0; });
}

}  // namespace

void IdOwners::assign(int id, const ParticipantKey& owner) {
  if (id < 0) throw std::invalid_argument("IdOwners: negative id " + std::to_string(id));
  if (is_zero(owner))
    throw std::invalid_argument("IdOwners: id " + std::to_string(id) + " given to an unknown participant");
  if (id >= size()) owners_.resize(static_cast<std::size_t>(id) + 1, ParticipantKey{});
  ParticipantKey& slot = owners_[static_cast<std::size_t>(id)];
  if (!is_zero(slot)) ids_.erase(slot);
  slot = owner;
  ids_[owner] = id;
}

std::string IdOwners::refusal(const ParticipantKey& sender) const {
  if (is_zero(sender)) return "the transport cannot tell its participant";
  if (const auto it = ids_.find(sender); it != ids_.end())
    return "its participant " + key_text(sender) + " already holds id " + std::to_string(it->second);
  return "";
}

Ownership IdOwners::check(int id, const ParticipantKey& sender) const {
  if (id < 0 || id >= size() || is_zero(sender)) return Ownership::Unknown;
  const ParticipantKey& owner = owners_[static_cast<std::size_t>(id)];
  if (is_zero(owner)) return Ownership::Unknown;
  return owner == sender ? Ownership::Owner : Ownership::Impostor;
}

Roster IdOwners::to_roster(std::uint64_t run_id, std::span<const int> revoked) const {
  Roster r;
  r.run_id = run_id;
  r.participants.reserve(owners_.size() * kParticipantKeyBytes);
  for (const ParticipantKey& k : owners_) r.participants.insert(r.participants.end(), k.begin(), k.end());
  for (const int id : revoked) {
    if (id < 0 || id >= size()) continue;
    std::fill_n(r.participants.begin() + static_cast<std::ptrdiff_t>(id * kParticipantKeyBytes), kParticipantKeyBytes,
                std::uint8_t{0});
  }
  return r;
}

IdOwners IdOwners::from_roster(const Roster& roster, int max_ids) {
  const std::size_t bytes = roster.participants.size();
  if (bytes % kParticipantKeyBytes != 0)
    throw std::invalid_argument("a roster of " + std::to_string(bytes) + " bytes is not a whole number of " +
                                std::to_string(kParticipantKeyBytes) + "-byte keys");
  if (bytes / kParticipantKeyBytes > static_cast<std::size_t>(std::max(max_ids, 0)))
    throw std::invalid_argument("a roster of " + std::to_string(bytes / kParticipantKeyBytes) + " ids for a flock of " +
                                std::to_string(max_ids));
  IdOwners owners;
  owners.owners_.resize(bytes / kParticipantKeyBytes, ParticipantKey{});
  for (std::size_t i = 0; i < owners.owners_.size(); ++i) {
    ParticipantKey k;
    std::copy_n(roster.participants.begin() + static_cast<std::ptrdiff_t>(i * kParticipantKeyBytes),
                kParticipantKeyBytes, k.begin());
    if (!is_zero(k)) owners.assign(static_cast<int>(i), k);
  }
  return owners;
}

std::string key_text(const ParticipantKey& key) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (const std::uint8_t b : key) {
    s += kHex[b >> 4];
    s += kHex[b & 0xF];
  }
  return s;
}

}  // namespace flocktrack::transport
