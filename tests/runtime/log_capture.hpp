// The nodes log through spdlog's default logger. While a LogCapture lives it
// is the default logger: every message is kept (payload only) for the test
// to look at, warnings and errors also go to stderr, and `on_message` (if
// set) is called with each message in the logging thread, so a test can
// react to one the moment a node writes it.
#pragma once

#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace flocktrack::runtime_test {

class LogCapture {
 public:
  explicit LogCapture(std::function<void(const std::string&)> on_message = {})
      : previous_(spdlog::default_logger()), sink_(std::make_shared<Sink>(std::move(on_message))) {
    auto to_stderr = std::make_shared<spdlog::sinks::stderr_sink_mt>();
    to_stderr->set_level(spdlog::level::warn);
    auto logger = std::make_shared<spdlog::logger>("runtime_test", spdlog::sinks_init_list{sink_, to_stderr});
    logger->set_level(spdlog::level::info);
    spdlog::set_default_logger(logger);
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  // How many messages so far contain `part`.
  int count(const std::string& part) const { return sink_->count(part); }

 private:
  class Sink final : public spdlog::sinks::base_sink<std::mutex> {
   public:
    explicit Sink(std::function<void(const std::string&)> on_message) : on_message_(std::move(on_message)) {}
    int count(const std::string& part) {
      std::lock_guard<std::mutex> lock(mutex_);
      int n = 0;
      for (const auto& m : messages_) n += m.find(part) != std::string::npos;
      return n;
    }

   protected:
    void sink_it_(const spdlog::details::log_msg& msg) override {  // called with mutex_ held
      messages_.emplace_back(msg.payload.data(), msg.payload.size());
      if (on_message_) on_message_(messages_.back());
    }
    void flush_() override {}

   private:
    std::function<void(const std::string&)> on_message_;
    std::vector<std::string> messages_;
  };

  std::shared_ptr<spdlog::logger> previous_;
  std::shared_ptr<Sink> sink_;
};

}  // namespace flocktrack::runtime_test
