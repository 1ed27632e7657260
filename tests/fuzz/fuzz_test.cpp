// A bounded random-mutation fuzz of every reader of hostile input (issues 14
// and 17): the scenario parser (from a file and from the wire), the --initial
// CSV reader (+3 engine steps), the record.pb checker, and the checks of
// received DDS samples (an agent's NeighbourInbox, the world's
// check_control). From a corpus of real inputs and of those that once hung,
// escaped or filled memory, each mutant must end in a value or the reader's
// own clear error, never another exception, a crash, a sanitizer report or a
// broken invariant (fuzz_inputs.hpp). Deterministic (fixed seeds), bounded
// (kMutants per corpus entry). Labels unit and fuzz.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "flocktrack/common/initial_state.hpp"
#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/run_recorder.hpp"
#include "flocktrack/world/control_check.hpp"
#include "flocktrack/world/simulation.hpp"
#include "fuzz_inputs.hpp"
#include "mutate.hpp"
#include "test_files.hpp"

namespace flocktrack::fuzz {
namespace {

using namespace flocktrack::testing_files;

constexpr int kMutants = 1000;

struct Tally {
  int accepted = 0, rejected = 0, diverged = 0;
  void add(Outcome o) {
    accepted += o == Outcome::Accepted;
    rejected += o == Outcome::Rejected;
    diverged += o == Outcome::Diverged;
  }
};

// Runs `one` on every corpus entry and kMutants − 1 mutants of it.
template <class One>
Tally fuzz_corpus(const std::vector<std::string>& corpus, std::uint64_t seed, One one) {
  std::mt19937_64 rng(seed);
  Tally tally;
  for (const std::string& entry : corpus) {
    for (int i = 0; i < kMutants; ++i) {
      const std::string input = i == 0 ? entry : mutate(entry, rng);
      try {
        tally.add(one(input));
      } catch (const Broken& e) {
        ADD_FAILURE() << e.what() << "\nfor an input of " << input.size() << " bytes:\n" << input.substr(0, 2000);
      }
    }
  }
  return tally;
}

std::vector<std::string> scenario_corpus() {
  const std::string sine = read_text(scenario_path("sine"));
  const std::string target_line =
      "target { sine { origin { x: 50 y: 295 } velocity { x: 35 y: 0 } amplitude { x: 0 y: -35 } omega: 1 phase: 0 } }";
  return {sine,
          read_text(scenario_path("circle")),
          read_text(scenario_path("circle_free")),
          read_text(source_dir() / "tests/data/tiny.pbtxt"),
          replaced(sine, "name: \"sine\"", "name: \"/../../../escaped\""),
          replaced(sine, "name: \"sine\"", "name: \"\\377\\376\""),
          replaced(sine, "agents: 120", "agents: 1000000"),
          replaced(sine, target_line, "target { replay { csv: \"/etc/passwd\" } }"),
          replaced(sine, target_line, "target { replay { csv: \"/dev/zero\" } }"),
          replaced(sine, target_line, "target { replay { csv: \"path.csv\" } }"),
          ""};
}

TEST(FuzzReaders, ScenarioParser) {
  const auto dir = scratch_dir();
  write_text(dir / "path.csv", "t,qx,qy\n0,0,0\n1,10,0\n");
  const Tally t = fuzz_corpus(scenario_corpus(), 20090512, [&](const std::string& s) { return scenario_text(s, dir); });
  std::printf("scenario parser: %d mutants accepted, %d rejected with a ScenarioError\n", t.accepted, t.rejected);
  EXPECT_GT(t.rejected, 0);
  EXPECT_GT(t.accepted, 0);
}

TEST(FuzzReaders, ScenarioFromTheWire) {
  // An agent parses whatever RunConfig::scenario_text a participant sends.
  const Tally t = fuzz_corpus(scenario_corpus(), 14, [](const std::string& s) { return scenario_from_the_wire(s); });
  std::printf("scenario from the wire: %d accepted, %d rejected with a ScenarioError\n", t.accepted, t.rejected);
  EXPECT_GT(t.rejected, 0);
  EXPECT_GT(t.accepted, 0);
}

TEST(FuzzReaders, InitialStateCsvAndTheEngine) {
  const auto dir = scratch_dir();
  const RunModel tiny = io::load_scenario_file(source_dir() / "tests/data/tiny.pbtxt");
  const std::vector<std::string> corpus = {
      "id,qx,qy,px,py\n0,-1e308,0,0,0\n1,1e308,0,0,0\n",  // the neighbour grid's endless loop
      "id,qx,qy,px,py\n0,400000000,10,0,0\n",             // runs away at step 2
      "id,qx,qy,px,py\n0,1,2,0,0\n1,5,5,0,0\n2,9,1,0.5,-0.5\n",
      "id,qx,qy,px,py\r\n0,1,2,0,0\r\n1,5,5,0,0\r\n",
      "id,qx,qy,px,py\n",
      ""};
  const Tally t = fuzz_corpus(corpus, 12345, [&](const std::string& s) { return initial_csv(s, dir, tiny, 2); });
  std::printf("initial CSV: %d ran, %d rejected with a CsvError, %d stopped with StateDiverged\n", t.accepted,
              t.rejected, t.diverged);
  EXPECT_GT(t.rejected, 0);
  EXPECT_GT(t.accepted, 0);
  EXPECT_GT(t.diverged, 0);
}

TEST(FuzzReaders, InitialStateCsv3d) {
  const auto dir = scratch_dir();
  const RunModel tiny = io::load_scenario_file(source_dir() / "tests/data/tiny.pbtxt");  // 2-D: read only
  const std::vector<std::string> corpus = {"id,qx,qy,qz,px,py,pz\n0,1,2,3,0,0,0\n1,5,5,5,0,1e-320,0\n",
                                           "id,qx,qy,qz,px,py,pz\n1,0,0,0,0,0,0\n0,1e308,-1e308,0,0,0,0\n"};
  const Tally t = fuzz_corpus(corpus, 3, [&](const std::string& s) { return initial_csv(s, dir, tiny, 3); });
  std::printf("initial CSV 3-D: %d read, %d rejected with a CsvError\n", t.accepted, t.rejected);
  EXPECT_GT(t.rejected, 0);
  EXPECT_GT(t.accepted, 0);
}

// A real record.pb: the tiny scenario for a few steps, a drop, the end frame.
std::string real_record(const std::filesystem::path& dir, bool finished) {
  const RunModel tiny = io::load_scenario_file(source_dir() / "tests/data/tiny.pbtxt");
  world::Simulation sim(tiny, Law::MultiCom,
                         random_initial_state(tiny.agents, tiny.dimensions, tiny.seed, tiny.box_lo, tiny.box_hi));
  {
    io::RunRecorder rec(dir, tiny, Law::MultiCom, {});
    rec.record_initial(sim.agents(), sim.metrics());
    for (int k = 1; k <= 4; ++k) {
      sim.step();
      if (k == 2) rec.record_dropped(1, k, "its process is gone");
      rec.record_step(sim.step_index(), sim.time(), sim.metrics(), sim.target_now().q, sim.agents());
    }
    if (finished) rec.finish(sim.agents(), true, "", 0.1);
  }
  return read_text(dir / "record.pb");
}

TEST(FuzzReaders, RecordFile) {
  const auto dir = scratch_dir();
  const std::string whole = real_record(dir / "whole", true);
  const std::string crashed = real_record(dir / "crashed", false);
  ASSERT_EQ(record_bytes(whole, dir), Outcome::Accepted);
  const std::vector<std::string> corpus = {whole, crashed, whole.substr(0, whole.size() / 2),
                                           std::string(4096, '\0'), ""};
  const Tally t = fuzz_corpus(corpus, 17, [&](const std::string& s) { return record_bytes(s, dir); });
  std::printf("record.pb: %d whole, %d cut short or not a record\n", t.accepted, t.rejected);
  EXPECT_GT(t.rejected, 0);
  EXPECT_GT(t.accepted, 0);
}

// Random byte scripts of hostile samples (fuzz_inputs.cpp decodes them).
template <class One>
Tally fuzz_scripts(std::uint64_t seed, int scripts, std::size_t max_bytes, One one) {
  std::mt19937_64 rng(seed);
  Tally tally;
  for (int i = 0; i < scripts; ++i) {
    const auto bytes = random_bytes(1 + rng() % max_bytes, rng);
    try {
      tally.add(one(bytes));
    } catch (const Broken& e) {
      ADD_FAILURE() << e.what() << " (script " << i << " of seed " << seed << ")";
    }
  }
  return tally;
}

TEST(FuzzMessages, NeighbourInbox) {
  const Tally t = fuzz_scripts(1, 3000, 600, [](std::span<const std::uint8_t> b) { return inbox_script(b); });
  std::printf("neighbour inbox: %d scripts all kept, %d with rejected samples\n", t.accepted, t.rejected);
  EXPECT_GT(t.rejected, 0);
}

TEST(FuzzMessages, ControlCheck) {
  const Tally t = fuzz_scripts(2, 3000, 200, [](std::span<const std::uint8_t> b) { return control_script(b); });
  std::printf("control check: %d scripts all accepted, %d with rejected controls\n", t.accepted, t.rejected);
  EXPECT_GT(t.rejected, 0);
}

// Found by fuzzing (wrong counts): a control whose neighbour count no flock
// can have (negative, or more than the other agents) used to pass
// check_control as Inexact when its u was within the bound, and
// world_node.cpp's miss count then computed truth − count: INT32_MIN
// overflowed (undefined behaviour), −10^6 added a million misses.
// check_control rejects it.
TEST(FuzzMessages, ImpossibleNeighbourCountIsRejected) {
  const RunModel tiny = io::load_scenario_file(source_dir() / "tests/data/tiny.pbtxt");
  world::Simulation sim(tiny, Law::MultiCom,
                        random_initial_state(tiny.agents, tiny.dimensions, tiny.seed, tiny.box_lo, tiny.box_hi));
  const world::StepTruth truth = world::step_truth(sim.model(), sim.agents(), sim.neighbours(), sim.target_now());
  for (const std::int32_t count : {-1, -1000000, std::numeric_limits<std::int32_t>::min(), tiny.agents}) {
    transport::Control c;
    c.id = 0;
    c.u = {truth.u[0].x(), truth.u[0].y(), truth.u[0].z()};
    c.neighbour_count = count;
    EXPECT_EQ(world::check_control(c, truth, 0, true), world::ControlVerdict::Rejected) << "count " << count;
  }
}

}  // namespace
}  // namespace flocktrack::fuzz
