// An in-process transport for unit tests: writers deliver to every reader of
// the same DDS topic name whose partitions intersect theirs, at once, and
// the bus logs what endpoints exist, so tests can check which topics and
// partitions an agent uses without any DDS.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "flocktrack/transport/participant.hpp"

namespace flocktrack::testing {

struct Bus {
  struct Endpoint {
    std::string topic;
    transport::Partitions partitions;
    std::vector<transport::NeighborState>* inbox = nullptr;  // readers only
  };
  std::set<Endpoint*> writers, readers;
  int writers_created = 0, readers_created = 0, partition_changes = 0;

  static bool meet(const transport::Partitions& a, const transport::Partitions& b) {
    for (const auto& x : a)
      if (std::find(b.begin(), b.end(), x) != b.end()) return true;
    return false;
  }
  std::vector<const Endpoint*> readers_on(const std::string& topic) const {
    std::vector<const Endpoint*> out;
    for (const Endpoint* r : readers)
      if (r->topic == topic) out.push_back(r);
    return out;
  }
};

// Only NeighborState endpoints are supported: that is what StateExchange uses.
class InProcessParticipant final : public transport::Participant {
 public:
  explicit InProcessParticipant(Bus& bus) : bus_(bus) {}
  std::string vendor() const override { return "in-process"; }

 protected:
  std::unique_ptr<transport::RawWriter> make_writer(transport::Topic topic, const std::string& name,
                                                    const transport::Partitions& partitions) override {
    check(topic);
    return std::make_unique<W>(bus_, name, partitions);
  }
  std::unique_ptr<transport::RawReader> make_reader(transport::Topic topic, const std::string& name,
                                                    const transport::Partitions& partitions) override {
    check(topic);
    return std::make_unique<R>(bus_, name, partitions);
  }

 private:
  static void check(transport::Topic topic) {
    if (topic != transport::Topic::State) throw std::logic_error("in-process participant: State topic only");
  }

  struct W final : transport::RawWriter {
    W(Bus& b, const std::string& name, const transport::Partitions& p) : bus(b), self{name, p} {
      bus.writers.insert(&self);
      ++bus.writers_created;
    }
    ~W() override { bus.writers.erase(&self); }
    void write(const void* sample) override {
      for (Bus::Endpoint* r : bus.readers)
        if (r->topic == self.topic && Bus::meet(r->partitions, self.partitions))
          r->inbox->push_back(*static_cast<const transport::NeighborState*>(sample));
    }
    void set_partitions(const transport::Partitions& p) override {
      self.partitions = p;
      ++bus.partition_changes;
    }
    int matched_readers() const override { return 0; }
    Bus& bus;
    Bus::Endpoint self;
  };

  struct R final : transport::RawReader {
    R(Bus& b, const std::string& name, const transport::Partitions& p) : bus(b), self{name, p, &inbox} {
      bus.readers.insert(&self);
      ++bus.readers_created;
    }
    ~R() override { bus.readers.erase(&self); }
    std::size_t take(void* out) override {
      auto& v = *static_cast<std::vector<transport::NeighborState>*>(out);
      v.insert(v.end(), inbox.begin(), inbox.end());
      const std::size_t n = inbox.size();
      inbox.clear();
      return n;
    }
    void set_partitions(const transport::Partitions& p) override {
      self.partitions = p;
      ++bus.partition_changes;
    }
    int matched_writers() const override { return 0; }
    Bus& bus;
    std::vector<transport::NeighborState> inbox;
    Bus::Endpoint self;
  };

  Bus& bus_;
};

}  // namespace flocktrack::testing
