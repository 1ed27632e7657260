// Which topic each message travels on, and the QoS meaning every backend must
// give it. Backends translate TopicQos to their vendor's QoS; they never pick
// their own.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "flocktrack/transport/messages.hpp"

namespace flocktrack::transport {

enum class Topic : std::uint8_t { Join, Assignment, Config, Status, Body, State, Control, Target, Roster };
inline constexpr int kTopicCount = 9;

struct TopicQos {
  bool reliable = true;
  // A reader that matches late still gets the writer's last `depth` samples
  // per instance. The lock-step barrier relies on it: a neighbour matched
  // after it wrote step k still delivers step k.
  bool transient_local = false;
  // Keep-last depth per instance (per key), never across instances.
  int depth = 1;
  // Keyed topics keep one history per key (the `key` field), so one busy
  // writer cannot push another writer's sample out of a reader's history.
  bool keyed = false;
};

template <class T>
struct TopicTraits;

#define FLOCKTRACK_TOPIC(TYPE, ID, NAME, RELIABLE, TRANSIENT, DEPTH, KEYED) \
  template <>                                                               \
  struct TopicTraits<TYPE> {                                                \
    static constexpr Topic id = Topic::ID;                                  \
    static constexpr std::string_view name = NAME;                          \
    static constexpr TopicQos qos{RELIABLE, TRANSIENT, DEPTH, KEYED};       \
  };

// The run's set-up and end travel reliable and transient-local: rare, and a
// late joiner must see them. The per-step data (Body, State, Control)
// travels best-effort and volatile: a reliable writer makes every reader
// acknowledge every sample (Fast DDS 2.9 piggybacks a HEARTBEAT on each DATA
// once a keep-last history is full), which was most of the datagrams and
// CPU of a step. Lock-step repairs losses itself: the nodes repeat what an
// open step still lacks (agent_node.hpp, world_node.hpp).
//               type            id          DDS topic name   rel.   t-local depth keyed
FLOCKTRACK_TOPIC(JoinRequest,    Join,       "ft_join",       true,  true,   1,    true)   // key: token
FLOCKTRACK_TOPIC(Assignment,     Assignment, "ft_assignment", true,  true,   1,    true)   // key: token
// Depth 4, unkeyed: a reader keeps the last configurations of every world on
// the domain, not only the newest one (with depth 1 the world's own, written
// last, could push another world's out of its reader before it looked, and
// the two worlds went unnoticed).
FLOCKTRACK_TOPIC(RunConfig,      Config,     "ft_config",     true,  true,   4,    false)
FLOCKTRACK_TOPIC(RunStatus,      Status,     "ft_status",     true,  true,   1,    false)
FLOCKTRACK_TOPIC(Body,           Body,       "ft_body",       false, false,  2,    true)   // key: id
FLOCKTRACK_TOPIC(NeighbourState, State,      "ft_state",      false, false,  2,    true)   // key: id
FLOCKTRACK_TOPIC(Control,        Control,    "ft_control",    false, false,  4,    true)   // key: id
// An external target source writes ahead of the world by at most 32 steps
// (it reads the world's RunStatus step), so a reliable, transient-local
// history of 64 holds every sample the world has not taken yet, also for a
// world reader that matched after the write.
FLOCKTRACK_TOPIC(TargetSample,   Target,     "ft_target",     true,  true,   64,   false)
// Written once when the flock is complete (lock-step) or as agents join (real
// time); an agent that matches late still gets the newest.
FLOCKTRACK_TOPIC(Roster,         Roster,     "ft_roster",     true,  true,   1,    false)
#undef FLOCKTRACK_TOPIC

std::string_view topic_name(Topic topic);
TopicQos topic_qos(Topic topic);

// The DDS topic name of `topic` split by `subtopic`: "ft_state" or
// "ft_state_<subtopic>". Subtopics are separate DDS topics, so discovery
// (e.g. Fast DDS's discovery server) only introduces endpoints that share one.
// Throws std::invalid_argument unless subtopic is [A-Za-z0-9_]*.
std::string dds_topic_name(Topic topic, const std::string& subtopic);

// Agent `id`'s Body travels on a subtopic of its own, so that an agent's
// discovery never shows it the other agents' body writers.
inline std::string body_subtopic(int id) {
  std::string s = "a";
  s += std::to_string(id);  // appended: "a" + to_string() draws a false -Wrestrict from GCC 12
  return s;
}

}  // namespace flocktrack::transport
