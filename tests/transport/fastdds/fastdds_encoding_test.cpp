// The Fast DDS mapping (type_bindings.hpp) and serialized_size() against
// Fast DDS's own encoder: every field of every message survives
// neutral -> generated -> CDR -> generated -> neutral bit for bit, and the
// encoder writes exactly serialized_size() bytes. No network.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "../conformance/topic_samples.hpp"
#include "flocktrack/transport/serialized_size.hpp"
#include "type_bindings.hpp"

namespace ft = flocktrack::transport;
namespace fi = flocktrack::transport::fastdds_impl;
using flocktrack::testing::equal;
using flocktrack::testing::rich_sample;

namespace {

template <ft::Topic T>
void check_topic() {
  using B = fi::Binding<T>;
  const typename B::Msg sent = rich_sample<typename B::Msg>();
  typename B::Dds d;
  fi::to_dds(sent, d);
  typename B::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&d)());
  ASSERT_TRUE(type.serialize(&d, &payload)) << ft::topic_name(T);
  EXPECT_EQ(payload.length, ft::serialized_size(sent)) << ft::topic_name(T);

  typename B::Dds back;
  ASSERT_TRUE(type.deserialize(&payload, &back)) << ft::topic_name(T);
  typename B::Msg received;
  fi::from_dds(back, received);
  EXPECT_TRUE(equal(sent, received)) << ft::topic_name(T);
}

}  // namespace

TEST(FastddsEncoding, EveryFieldRoundTripsAndSerializedSizeIsTheEncodersLength) {
  // Every message type of topics.hpp, so a new topic is checked too.
  flocktrack::testing::for_each_topic([]<class T>() { check_topic<ft::TopicTraits<T>::id>(); });
}

TEST(FastddsEncoding, EqualityTellsEveryFieldApart) {
  // The derived equality must see a change in the last field of a message
  // (the consensus share of a NeighbourState was once not compared).
  ft::NeighbourState a = rich_sample<ft::NeighbourState>(), b = a;
  EXPECT_TRUE(equal(a, b));
  b.degree += 1;
  EXPECT_FALSE(equal(a, b));
  b = a;
  b.estimate_p[2] = -b.estimate_p[2];
  EXPECT_FALSE(equal(a, b));
  ft::Control c = rich_sample<ft::Control>(), e = c;
  e.load.rejected_samples += 1;
  EXPECT_FALSE(equal(c, e));
}
