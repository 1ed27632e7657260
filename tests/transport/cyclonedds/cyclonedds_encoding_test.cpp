// The Cyclone DDS mapping (type_mapping.hpp) and serialized_size() against
// Cyclone's own XCDR1 stream writer, with the topic descriptors idlc
// generated: every field of every message survives
// neutral -> C -> CDR -> C -> neutral bit for bit, and the stream holds
// exactly serialized_size() bytes after the 4-byte encapsulation header.
// No network.
#include <gtest/gtest.h>

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/q_protocol.h>

#include "../conformance/topic_samples.hpp"
#include "flocktrack/transport/serialized_size.hpp"
#include "type_mapping.hpp"

namespace ft = flocktrack::transport;
namespace ci = flocktrack::transport::cyclonedds_impl;
using flocktrack::testing::equal;
using flocktrack::testing::rich_sample;

namespace {

constexpr std::uint64_t kEncapsulationHeader = 4;

template <ft::Topic T>
void check_topic() {
  using M = ci::Mapping<T>;
  const typename M::Msg sent = rich_sample<typename M::Msg>();
  typename M::C c{};
  M::to_c(sent, c);
  dds_ostream_t os;
  dds_ostream_init(&os, 0, CDR_ENC_VERSION_1);
  dds_stream_write(&os, reinterpret_cast<const char*>(&c), M::desc().m_ops);
  EXPECT_EQ(os.m_index + kEncapsulationHeader, ft::serialized_size(sent)) << ft::topic_name(T);

  typename M::C back{};
  dds_istream_t is;
  dds_istream_init(&is, os.m_index, os.m_buffer, CDR_ENC_VERSION_1);
  dds_stream_read(&is, reinterpret_cast<char*>(&back), M::desc().m_ops);
  typename M::Msg received;
  M::from_c(back, received);
  EXPECT_TRUE(equal(sent, received)) << ft::topic_name(T);
  dds_sample_free(&back, &M::desc(), DDS_FREE_CONTENTS);
  dds_istream_fini(&is);
  dds_ostream_fini(&os);
}

}  // namespace

TEST(CycloneddsEncoding, EveryFieldRoundTripsAndSerializedSizeIsTheEncodersLength) {
  // Every message type of topics.hpp, so a new topic is checked too.
  flocktrack::testing::for_each_topic([]<class T>() { check_topic<ft::TopicTraits<T>::id>(); });
}
