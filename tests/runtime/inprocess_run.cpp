#include "inprocess_run.hpp"

#include "flocktrack/inprocess/inprocess_participant.hpp"
#include "flocktrack/transport/topics.hpp"

namespace flocktrack::runtime_test {

InProcessRun::InProcessRun(const RunModel& scenario, world::WorldOptions world, agent::AgentOptions agent,
                           inprocess::LossModel loss, std::chrono::seconds watchdog)
    : scenario_(scenario), world_options_(std::move(world)), agent_options_(agent), bus_(std::move(loss)) {
  watchdog_ = std::thread([this, watchdog] { watch(watchdog); });
}

InProcessRun::~InProcessRun() {
  world_stop_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& a : agents_) a->stop = true;
  }
  if (world_thread_.joinable()) world_thread_.join();
  for (auto& a : agents_) join(*a);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  done_changed_.notify_all();
  watchdog_.join();
}

void InProcessRun::use_realtime(world::RealtimeWorldOptions world, agent::RealtimeAgentOptions agent) {
  realtime_world_ = world;
  realtime_agent_ = std::move(agent);
}

void InProcessRun::start_world() {
  world_participant_ = std::make_unique<inprocess::InProcessParticipant>(bus_, "world");
  world_thread_ = std::thread([this] {
    try {
      world_exit_ = realtime_world_ ? world::run_realtime_world(*world_participant_, scenario_, world_options_,
                                                                *realtime_world_, world_stop_)
                                    : world::WorldNode(*world_participant_, scenario_, world_options_).run(world_stop_);
    } catch (const std::exception& e) {
      record_error(std::string("world: ") + e.what());
    }
  });
}

int InProcessRun::start_agent() {
  std::lock_guard<std::mutex> lock(mutex_);
  const int index = static_cast<int>(agents_.size());
  auto node = std::make_unique<Node>();
  node->participant = std::make_unique<inprocess::InProcessParticipant>(bus_, "agent-" + std::to_string(index));
  Node& n = *node;
  n.thread = std::thread([this, &n, index] {
    try {
      n.exit = realtime_agent_ ? agent::run_realtime_agent(*n.participant, agent_options_, *realtime_agent_, n.stop)
                               : agent::AgentNode(*n.participant, agent_options_).run(n.stop);
    } catch (const std::exception& e) {
      record_error("agent-" + std::to_string(index) + ": " + e.what());
    }
  });
  agents_.push_back(std::move(node));
  return index;
}

int InProcessRun::stop_agent(int index) {
  Node* node = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    node = agents_.at(static_cast<std::size_t>(index)).get();
  }
  node->stop = true;
  join(*node);
  return node->exit;
}

void InProcessRun::join(Node& node) {
  if (node.thread.joinable()) node.thread.join();
  node.participant.reset();
}

void InProcessRun::wait() {
  if (world_thread_.joinable()) world_thread_.join();
  std::vector<Node*> nodes;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& a : agents_) nodes.push_back(a.get());
  }
  for (Node* n : nodes) join(*n);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;  // the watchdog's work is over
  }
  done_changed_.notify_all();
}

int InProcessRun::agent_exit(int index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return agents_.at(static_cast<std::size_t>(index))->exit;
}

std::string InProcessRun::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void InProcessRun::record_error(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  error_ += (error_.empty() ? "" : "; ") + what;
}

void InProcessRun::watch(std::chrono::seconds limit) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (done_changed_.wait_for(lock, limit, [this] { return done_; })) return;
  fired_ = true;
  world_stop_ = true;
  for (auto& a : agents_) a->stop = true;
}

int InProcessRun::agents_with_id() const {
  int count = 0;
  for (const auto& r : bus_.readers())
    if (r.topic == transport::Topic::Body) ++count;
  return count;
}

std::string InProcessRun::participant_of(int id) const {
  std::string subtopic = "a";  // the world's body subtopic for this id
  subtopic += std::to_string(id);
  const auto readers = bus_.readers_on(transport::dds_topic_name(transport::Topic::Body, subtopic));
  return readers.empty() ? "" : readers.front().participant;
}

bool InProcessRun::wait_until(const std::function<bool()>& ready, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace flocktrack::runtime_test
