// How both worlds end a run: the last RunStatus (Done or Aborted), then a
// wait until every agent has acknowledged it, so that the participant does
// not go while the status is still on its way. Under --delay a datagram is
// held for up to seconds, and one the receiver lost is repaired only after a
// round trip: a fixed 500 ms, all there was before, left 120 agents at
// n = 120 without the end, and each exited 1 after --world-timeout.
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <string>
#include <thread>

#include "flocktrack/transport/participant.hpp"

namespace flocktrack::world {

// Bounded: a killed or paused agent that is still matched never acknowledges.
// A world told to stop (SIGTERM, SIGINT) waits less: the launcher kills what
// has not exited 3 s after its SIGTERM, and the world's summary comes after.
inline constexpr std::chrono::milliseconds kEndAcknowledgmentWait{5000};
inline constexpr std::chrono::milliseconds kEndAcknowledgmentWaitWhenStopped{500};
// And at least this long in any case: what else the world wrote last is
// still on its way to readers that are not agents (a second world on the
// domain learns of this one from its RunConfig, and exits too).
inline constexpr std::chrono::milliseconds kEndLingerAtLeast{500};

inline void end_run(transport::Writer<transport::RunStatus>& status, const transport::RunStatus& last,
                    bool stopped) {
  const auto written = std::chrono::steady_clock::now();
  status.write(last);
  const auto bound = stopped ? kEndAcknowledgmentWaitWhenStopped : kEndAcknowledgmentWait;
  if (!status.wait_for_acknowledgments(bound))
    spdlog::info("world: not every agent acknowledged the end of the run within {} ms ({} status readers matched)",
                 bound.count(), status.matched_readers());
  std::this_thread::sleep_until(written + kEndLingerAtLeast);
}

}  // namespace flocktrack::world
