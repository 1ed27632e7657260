// Test support: one way to build, recognise and compare a sample of every
// message type, so that a test can run over every Topic of topics.hpp and
// check each against the QoS topic_qos() gives it at run time.
#pragma once

#include <bit>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "flocktrack/transport/message_fields.hpp"
#include "flocktrack/transport/messages.hpp"
#include "flocktrack/transport/topics.hpp"

namespace flocktrack::testing {

namespace ft = flocktrack::transport;

// Calls f.template operator()<T>() for every message type, in Topic order.
template <class F>
void for_each_topic(F&& f) {
  f.template operator()<ft::JoinRequest>();
  f.template operator()<ft::Assignment>();
  f.template operator()<ft::RunConfig>();
  f.template operator()<ft::RunStatus>();
  f.template operator()<ft::Body>();
  f.template operator()<ft::NeighbourState>();
  f.template operator()<ft::Control>();
  f.template operator()<ft::TargetSample>();
  f.template operator()<ft::Roster>();
}

template <class T>
ft::TopicQos qos_of() {
  return ft::topic_qos(ft::TopicTraits<T>::id);
}
template <class T>
std::string name_of() {
  return std::string(ft::topic_name(ft::TopicTraits<T>::id));
}

// A sample whose key field (the IDL @key where the type has one, else a
// field of its own) holds `key` and whose sequence field holds `seq`. On an
// unkeyed topic samples of different `key` are one instance all the same.
template <class T>
T sample(std::uint64_t key, std::uint32_t seq);

template <>
inline ft::JoinRequest sample(std::uint64_t key, std::uint32_t seq) {
  return {key, static_cast<std::int32_t>(seq), "host-" + std::to_string(key)};
}
template <>
inline ft::Assignment sample(std::uint64_t key, std::uint32_t seq) {
  return {key, static_cast<std::int32_t>(seq)};
}
template <>
inline ft::RunConfig sample(std::uint64_t key, std::uint32_t seq) {
  return {key, "scenario " + std::to_string(seq), "multi", static_cast<std::int32_t>(seq)};
}
template <>
inline ft::RunStatus sample(std::uint64_t key, std::uint32_t seq) {
  return {key, ft::RunPhase::Running, seq, "status " + std::to_string(seq)};
}
template <>
inline ft::Body sample(std::uint64_t key, std::uint32_t seq) {
  ft::Body b;
  b.id = static_cast<std::int32_t>(key);
  b.step = seq;
  b.q = {double(key), double(seq), 0};
  return b;
}
template <>
inline ft::NeighbourState sample(std::uint64_t key, std::uint32_t seq) {
  return {static_cast<std::int32_t>(key), seq, {double(key), double(seq), 0}, {0, 0, 0}};
}
template <>
inline ft::Control sample(std::uint64_t key, std::uint32_t seq) {
  ft::Control c;
  c.id = static_cast<std::int32_t>(key);
  c.step = seq;
  c.u = {double(seq), 0, 0};
  return c;
}

template <>
inline ft::TargetSample sample(std::uint64_t key, std::uint32_t seq) {
  return {key, seq, 0.02 * seq, {double(key), double(seq), 0}, {0, 0, 0}};
}
template <>
inline ft::Roster sample(std::uint64_t key, std::uint32_t seq) {
  ft::Roster r;
  r.run_id = key;
  r.participants.assign(ft::kParticipantKeyBytes, 0xA5);  // one id; seq in its first 4 bytes
  for (int b = 0; b < 4; ++b) r.participants[b] = static_cast<std::uint8_t>(seq >> (8 * b));
  return r;
}

// (key, seq) of a sample built by sample().
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::JoinRequest& m) {
  return {m.token, static_cast<std::uint32_t>(m.pid)};
}
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::Assignment& m) {
  return {m.token, static_cast<std::uint32_t>(m.id)};
}
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::RunConfig& m) {
  return {m.run_id, static_cast<std::uint32_t>(m.agents)};
}
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::RunStatus& m) { return {m.run_id, m.step}; }
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::Body& m) {
  return {static_cast<std::uint64_t>(m.id), m.step};
}
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::NeighbourState& m) {
  return {static_cast<std::uint64_t>(m.id), m.step};
}
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::Control& m) {
  return {static_cast<std::uint64_t>(m.id), m.step};
}
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::TargetSample& m) { return {m.run_id, m.step}; }
inline std::pair<std::uint64_t, std::uint32_t> key_seq(const ft::Roster& m) {
  std::uint32_t seq = 0;
  for (int b = 0; b < 4 && b < static_cast<int>(m.participants.size()); ++b)
    seq |= static_cast<std::uint32_t>(m.participants[b]) << (8 * b);
  return {m.run_id, seq};
}

template <class T>
std::vector<std::pair<std::uint64_t, std::uint32_t>> key_seqs(const std::vector<T>& samples) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> out;
  for (const T& s : samples) out.push_back(key_seq(s));
  return out;
}

// ---- field-by-field equality, doubles bit for bit ------------------------------

inline bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
inline bool same(const ft::Vec3& a, const ft::Vec3& b) {
  return same(a[0], b[0]) && same(a[1], b[1]) && same(a[2], b[2]);
}
inline bool same(ft::RunPhase a, ft::RunPhase b) { return a == b; }
inline bool same(const std::string& a, const std::string& b) { return a == b; }
inline bool same(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) { return a == b; }
template <class T>
  requires std::is_integral_v<T>
bool same(T a, T b) {
  return a == b;
}
inline bool same(const ft::StepLoad& a, const ft::StepLoad& b);

// From the one field list of each message (message_fields.hpp): a field added
// to a message is compared here without a word written.
#define FLOCKTRACK_SAME_FIELD(f) &&same(a.f, b.f)
#define FLOCKTRACK_EQUAL(Type, FIELDS) \
  inline bool equal(const ft::Type& a, const ft::Type& b) { return true FIELDS(FLOCKTRACK_SAME_FIELD); }
FLOCKTRACK_FOR_EACH_MESSAGE(FLOCKTRACK_EQUAL)
#undef FLOCKTRACK_EQUAL
#undef FLOCKTRACK_SAME_FIELD

inline bool same(const ft::StepLoad& a, const ft::StepLoad& b) { return equal(a, b); }

// A sample of each type with every field set to a value that tells a wrong
// mapping apart: extremes, signs, -0.0, subnormals, non-ASCII and long strings.
template <class T>
T rich_sample();

template <>
inline ft::JoinRequest rich_sample() {
  return {0xFEDCBA9876543210ull, -12345, "host-\xc3\xa4-\xce\xbb"};
}
template <>
inline ft::Assignment rich_sample() {
  return {0x8000000000000001ull, 119};
}
template <>
inline ft::RunConfig rich_sample() {
  return {0xAAAABBBBCCCCDDDDull, std::string(100000, 'x') + "end", "multi", -3};
}
template <>
inline ft::RunStatus rich_sample() {
  return {78, ft::RunPhase::Aborted, 4294967295u, "agent 17 missed the deadline: \xc3\xbc" "n\xc3\xaf" "code"};
}
template <>
inline ft::Body rich_sample() {
  return {17, 123456, 1.0 / 3.0, {1.5, -2.25, 1e-300}, {-0.0, 4.9e-324, -1.7976931348623157e308},
          {10, 20, 30}, {0.1, 0.2, 0.3}, 9, 118, {-45.5, 1e-308, 0.25}, true, 4294967295u};
}
template <>
inline ft::NeighbourState rich_sample() {
  return {-9, 4294967295u, {1.0 / 7, -1.0 / 9, 1e-310}, {123456.789, -0.5, 2.0}, {-0.0, 4.9e-324, 1e300},
          {-1.0 / 3, 2.5, -7.0}, -2147483647, true};
}
template <>
inline ft::Control rich_sample() {
  return {12, 345, {-0.001, 0.002, 1.0 / 3}, 8, 0x9E3779B97F4A7C15ull, {11, 9, 0xFFFFFFFFFFull, 4, 1ull << 40, 2, 3}, true};
}
template <>
inline ft::TargetSample rich_sample() {
  return {0x0123456789ABCDEFull, 4294967295u, -0.0, {310.5, -1e-320, 45}, {-35.0 / 3, 1.7976931348623157e308, -0.0}};
}
template <>
inline ft::Roster rich_sample() {
  ft::Roster r;
  r.run_id = 0xFFFFFFFFFFFFFFFFull;
  // 1000 ids (an odd number of bytes past any alignment) with zeros and 0xFF among them.
  for (int i = 0; i < 1000 * static_cast<int>(ft::kParticipantKeyBytes) + 3; ++i)
    r.participants.push_back(static_cast<std::uint8_t>((i * 37) % 256));
  return r;
}

}  // namespace flocktrack::testing
