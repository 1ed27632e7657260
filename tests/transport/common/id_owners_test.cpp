// The id -> participant table behind the identity checks (id_owners.hpp).
#include "flocktrack/transport/id_owners.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace ft = flocktrack::transport;

namespace {

ft::ParticipantKey key(std::uint8_t b) {
  ft::ParticipantKey k{};
  k[0] = b;
  k[11] = static_cast<std::uint8_t>(b + 1);
  return k;
}

TEST(IdOwners, TheOwnerPassesAnyoneElseIsAnImpostor) {
  ft::IdOwners owners;
  owners.assign(0, key(1));
  owners.assign(3, key(2));
  EXPECT_EQ(owners.check(0, key(1)), ft::Ownership::Owner);
  EXPECT_EQ(owners.check(0, key(2)), ft::Ownership::Impostor);
  EXPECT_EQ(owners.check(3, key(2)), ft::Ownership::Owner);
  EXPECT_EQ(owners.check(3, key(1)), ft::Ownership::Impostor);
  EXPECT_EQ(owners.size(), 4);
}

TEST(IdOwners, IdsNotGivenAndUnknownSendersAreUnknown) {
  ft::IdOwners owners;
  owners.assign(2, key(7));
  EXPECT_EQ(owners.check(0, key(7)), ft::Ownership::Unknown);  // a gap
  EXPECT_EQ(owners.check(5, key(7)), ft::Ownership::Unknown);  // past the end
  EXPECT_EQ(owners.check(-1, key(7)), ft::Ownership::Unknown);
  EXPECT_EQ(owners.check(2, ft::ParticipantKey{}), ft::Ownership::Unknown);  // the backend could not tell
}

TEST(IdOwners, RefusesANegativeIdAndAZeroKey) {
  ft::IdOwners owners;
  EXPECT_THROW(owners.assign(-1, key(1)), std::invalid_argument);
  EXPECT_THROW(owners.assign(0, ft::ParticipantKey{}), std::invalid_argument);
}

TEST(IdOwners, TheRosterCarriesTheTableBothWays) {
  ft::IdOwners owners;
  owners.assign(0, key(10));
  owners.assign(2, key(30));
  const ft::Roster r = owners.to_roster(77);
  EXPECT_EQ(r.run_id, 77u);
  ASSERT_EQ(r.participants.size(), 3 * ft::kParticipantKeyBytes);
  EXPECT_EQ(r.participants[0], 10);
  EXPECT_EQ(r.participants[2 * ft::kParticipantKeyBytes], 30);
  const ft::IdOwners back = ft::IdOwners::from_roster(r, 3);
  EXPECT_EQ(back.size(), 3);
  EXPECT_EQ(back.check(0, key(10)), ft::Ownership::Owner);
  EXPECT_EQ(back.check(1, key(10)), ft::Ownership::Unknown);
  EXPECT_EQ(back.check(2, key(30)), ft::Ownership::Owner);
  EXPECT_EQ(back.check(2, key(10)), ft::Ownership::Impostor);
}

// A dropped agent's id goes out as not given: that agent then reads from
// the roster that it no longer holds its id; the others keep theirs.
TEST(IdOwners, RevokedIdsGoOutAsNotGiven) {
  ft::IdOwners owners;
  owners.assign(0, key(10));
  owners.assign(1, key(20));
  owners.assign(2, key(30));
  const std::vector<int> revoked{1, 7, -1};  // 7 and -1 hold no place: ignored
  const ft::IdOwners back = ft::IdOwners::from_roster(owners.to_roster(5, revoked), 3);
  EXPECT_EQ(back.size(), 3);
  EXPECT_EQ(back.check(0, key(10)), ft::Ownership::Owner);
  EXPECT_EQ(back.check(1, key(20)), ft::Ownership::Unknown);
  EXPECT_EQ(back.check(2, key(30)), ft::Ownership::Owner);
  EXPECT_EQ(owners.check(1, key(20)), ft::Ownership::Owner) << "the world's own table is unchanged";
}

TEST(IdOwners, RefusesARosterOfPartKeysOrMoreIdsThanTheFlock) {
  ft::Roster r;
  r.participants.assign(ft::kParticipantKeyBytes + 5, 1);
  EXPECT_THROW(ft::IdOwners::from_roster(r, 10), std::invalid_argument);
  r.participants.assign(4 * ft::kParticipantKeyBytes, 1);
  EXPECT_THROW(ft::IdOwners::from_roster(r, 3), std::invalid_argument);
  EXPECT_NO_THROW(ft::IdOwners::from_roster(r, 4));
}

TEST(IdOwners, OneIdPerParticipantAndOnlyToAKnownOne) {
  ft::IdOwners owners;
  EXPECT_EQ(owners.refusal(key(1)), "");
  owners.assign(4, key(1));
  EXPECT_NE(owners.refusal(key(1)).find("already holds id 4"), std::string::npos) << owners.refusal(key(1));
  EXPECT_EQ(owners.refusal(key(2)), "");
  EXPECT_NE(owners.refusal(ft::ParticipantKey{}).find("cannot tell"), std::string::npos);
}

TEST(KeyText, IsTwentyFourHexDigits) { EXPECT_EQ(ft::key_text(key(0xAB)), "ab00000000000000000000ac"); }

}  // namespace
