// When to send a repeat of a sample that may have been lost. The lock-step
// data travels best-effort: nothing is acknowledged, so a sender repeats
// what an open step still needs, first after `first`, then at doubling
// intervals up to `cap`. A healthy step ends before the first repeat, so
// repeats cost nothing unless something was lost, a match was late or a
// process was slow; doubling keeps a long stall (a paused process) from
// flooding the others. Pure: the caller passes the clock.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>

namespace flocktrack {

class Backoff {
 public:
  using Clock = std::chrono::steady_clock;
  using Duration = std::chrono::microseconds;

  Backoff(Duration first, Duration cap) : first_(first), cap_(std::max(first, cap)) {}

  // The first repeat of a step: twice the recent step time, so a healthy
  // step never repeats, but within [floor, cap]. The cap matters: repeats
  // make a step slower, and a first repeat that grew with the step time
  // would feed on itself.
  static Duration first_repeat(Clock::duration step_time, Duration floor, Duration cap) {
    return std::clamp(std::chrono::duration_cast<Duration>(2 * step_time), floor, std::max(floor, cap));
  }

  // The original was sent at `now`: the first repeat is due `first` later.
  void restart(Clock::time_point now) {
    interval_ = first_;
    due_ = now + interval_;
  }
  bool due(Clock::time_point now) const { return now >= due_; }
  // A repeat was sent at `now`: the next one waits twice as long (up to cap).
  void sent(Clock::time_point now) {
    interval_ = std::min(cap_, interval_ * 2);
    due_ = now + interval_;
  }
  Clock::time_point next_due() const { return due_; }

 private:
  Duration first_, cap_;
  Duration interval_{0};
  Clock::time_point due_{};
};

// After a reader matched a writer late, its open step's sample is re-sent
// now and twice more, 4 and 8 ms apart, and then no more: the writer side of
// a match completes before the reader side, which drops what arrives first,
// so one re-send is not enough; but most late matches are readers whose
// range only touched the writer's cell and that do not need the sample, so
// an unbounded burst (it used to double on to the cap while the step stayed
// open) was ~40 % of all samples sent at 120 agents. A reader that needed it
// and matched later still gets it from the step's ordinary repeats.
class LateMatchResend {
 public:
  using Clock = Backoff::Clock;
  static constexpr int kSends = 3;
  static constexpr std::chrono::milliseconds kFirstGap{4};

  void start(Clock::time_point now) {
    left_ = kSends;
    gap_ = kFirstGap;
    due_ = now;
  }
  bool due(Clock::time_point now) const { return left_ > 0 && now >= due_; }
  void sent(Clock::time_point now) {
    --left_;
    due_ = now + gap_;
    gap_ *= 2;
  }
  // Clock::time_point::max() once the burst is over.
  Clock::time_point next_due() const { return left_ > 0 ? due_ : Clock::time_point::max(); }

 private:
  int left_ = 0;
  Clock::duration gap_{kFirstGap};
  Clock::time_point due_{};
};

// How long a healthy step takes: the median of the last 32 steps that no
// timed repeat completed. The first repeat is scaled on it. Not on the mean, which a few
// very slow steps (loss, a paused process) would pull up until every repair
// waited for the cap; and not on the shortest step, which on a shared, noisy
// machine is far below a typical one, so that ordinary steps repeated their
// samples for nothing and loaded the machine further (at 60 agents under
// load, ~0.2 needless repeats per agent-step).
//
// A step that a timed repeat completed is left out (Karn's rule, as TCP
// leaves retransmitted segments out of its round-trip estimate): such
// a step lasts as long as the first repeat, so under steady loss, where
// every step needs one, the median would climb to twice itself and on to the
// cap, and every step would wait for the cap. A slow step that no repeat
// completed (a loaded machine) is kept: that is what the estimate must
// follow.
class HealthyStepTime {
 public:
  void record(Backoff::Clock::duration step, bool repaired) {
    if (repaired) return;
    recent_[next_++ % recent_.size()] = step;
    count_ = std::min(count_ + 1, recent_.size());
  }
  Backoff::Clock::duration get() const {
    if (count_ == 0) return Backoff::Clock::duration::zero();
    std::array<Backoff::Clock::duration, 32> sorted = recent_;
    const auto end = sorted.begin() + static_cast<std::ptrdiff_t>(count_);
    const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(count_ / 2);
    std::nth_element(sorted.begin(), middle, end);
    return *middle;
  }

 private:
  std::array<Backoff::Clock::duration, 32> recent_{};
  std::size_t next_ = 0, count_ = 0;
};

}  // namespace flocktrack
