// A bounded random-mutation fuzz of the scenario parser and the --initial CSV
// reader (issue 17): from a corpus of real files and the inputs that once hung,
// escaped or filled memory, each mutant must give a value or the reader's own
// error (ScenarioError, CsvError), never another exception, a crash or a hang.
// A CSV that reads is also run 3 steps in the engine (StateDiverged allowed).
// Deterministic (fixed seed), bounded (kMutants per corpus entry).
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "flocktrack/io/scenario.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "flocktrack/world/simulation.hpp"
#include "test_files.hpp"

namespace flocktrack::world {
namespace {

using namespace flocktrack::testing_files;

constexpr int kMutants = 1000;

// Bytes and tokens that reach the readers' edge cases.
const std::vector<std::string> kTokens = {
    "0", "-1", "1e308", "-1e308", "nan", "inf", "1e-320", "2147483648", "99999999999", "\"", "{", "}", ":", ",",
    "\n", "\r", "\xff", std::string(1, '\0'), "/../", "..", "/etc/passwd", "/dev/zero", "agents: 1000000", "name: \"/../x\"",
    "replay { csv: \"/etc/passwd\" }", "dimensions: 3", "#", " ", "9e9", "0x10", "1,2,3,4,5", "id,qx,qy,px,py\n"};

std::string mutate(std::string text, std::mt19937_64& rng) {
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = text.empty() ? 0 : rng() % (text.size() + 1);
    switch (rng() % 5) {
      case 0:  // flip a byte
        if (!text.empty()) text[at % text.size()] = static_cast<char>(rng() % 256);
        break;
      case 1:  // delete a run
        if (!text.empty()) text.erase(at % text.size(), 1 + rng() % 16);
        break;
      case 2:  // insert a token
        text.insert(at, kTokens[rng() % kTokens.size()]);
        break;
      case 3: {  // duplicate a run
        if (text.empty()) break;
        const std::size_t from = rng() % text.size();
        text.insert(at, text.substr(from, 1 + rng() % 64));
        break;
      }
      default:  // cut the end
        text.resize(at);
        break;
    }
  }
  return text;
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
  std::mt19937_64 rng(20090512);
  int accepted = 0, rejected = 0;
  for (const std::string& seed : scenario_corpus()) {
    for (int i = 0; i < kMutants; ++i) {
      const std::string text = i == 0 ? seed : mutate(seed, rng);
      try {
        const io::Scenario s = io::parse_scenario(text, dir);
        ++accepted;
        EXPECT_LE(s.agents, io::kMaxAgents);
        EXPECT_LE(s.steps, io::kMaxSteps);
      } catch (const io::ScenarioError&) {
        ++rejected;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not a ScenarioError: " << e.what() << "\nfor:\n" << text;
      }
    }
  }
  std::printf("scenario parser: %d mutants accepted, %d rejected with a ScenarioError\n", accepted, rejected);
  EXPECT_GT(rejected, 0);
  EXPECT_GT(accepted, 0);
}

TEST(FuzzReaders, InitialStateCsvAndTheEngine) {
  const auto dir = scratch_dir();
  const io::Scenario tiny = io::load_scenario_file(source_dir() / "tests/data/tiny.pbtxt");
  const std::vector<std::string> corpus = {
      "id,qx,qy,px,py\n0,-1e308,0,0,0\n1,1e308,0,0,0\n",  // the neighbour grid's endless loop
      "id,qx,qy,px,py\n0,400000000,10,0,0\n",             // runs away at step 2
      "id,qx,qy,px,py\n0,1,2,0,0\n1,5,5,0,0\n2,9,1,0.5,-0.5\n",
      "id,qx,qy,px,py\r\n0,1,2,0,0\r\n1,5,5,0,0\r\n",
      "id,qx,qy,px,py\n",
      ""};
  std::mt19937_64 rng(12345);
  int ran = 0, rejected = 0, diverged = 0;
  for (const std::string& seed : corpus) {
    for (int i = 0; i < kMutants; ++i) {
      const std::string text = i == 0 ? seed : mutate(seed, rng);
      write_text(dir / "initial.csv", text);
      try {
        const auto agents = io::read_state_csv(dir / "initial.csv", 2);
        Simulation sim(tiny, Law::MultiCom, agents);
        for (int k = 0; k < 3; ++k) sim.step();
        ++ran;
      } catch (const io::CsvError&) {
        ++rejected;
      } catch (const StateDiverged&) {
        ++diverged;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not a CsvError or StateDiverged: " << e.what() << "\nfor:\n" << text;
      }
    }
  }
  std::printf("initial CSV: %d ran, %d rejected with a CsvError, %d stopped with StateDiverged\n", ran, rejected,
              diverged);
  EXPECT_GT(rejected, 0);
  EXPECT_GT(ran, 0);
  EXPECT_GT(diverged, 0);
}

}  // namespace
}  // namespace flocktrack::world
