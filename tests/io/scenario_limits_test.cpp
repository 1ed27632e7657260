// What a scenario may ask for: its name (which names the output folder; a
// name like "/../../x" escaped out/, invalid UTF-8 broke the report), the
// work of the run (agents, steps, density: 10^6 agents in a 90 m box once
// took minutes and gigabytes), and which files its replay target may open.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "flocktrack/common/run_model.hpp"
#include "flocktrack/io/scenario.hpp"
#include "test_files.hpp"

namespace flocktrack::io {
namespace {

using namespace flocktrack::testing_files;

std::string sine_text() { return read_text(scenario_path("sine")); }

std::string error_of(const std::string& text, const std::filesystem::path& base_dir) {
  try {
    parse_scenario(text, base_dir);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ScenarioError";
  return "";
}

std::string with_name(const std::string& name) {
  return replaced(sine_text(), "name: \"sine\"", "name: \"" + name + "\"");
}

TEST(ScenarioName, PlainNamesAreAccepted) {
  for (const std::string& name : std::vector<std::string>{"sine", "circle_free", "run-2.b", "A", std::string(64, 'x')})
    EXPECT_EQ(parse_scenario(with_name(name), source_dir()).name, name);
}

TEST(ScenarioName, NamesThatEscapeHideOrAreNotAsciiAreRejected) {
  // Before: "/../../../escaped" made out/sim-<name>-<law> a folder outside out/,
  // and invalid UTF-8 reached summary.json (the report then failed with a traceback).
  const std::string rule = "name must be 1 to 64 characters of A-Z a-z 0-9 _ . - not starting with '.'";
  for (const std::string& name : std::vector<std::string>{"/../../../escaped", "../up", "a/b", ".hidden", "..", "with space", "tab\\there",
                                 "caf\\303\\251", "\\377\\376", std::string(65, 'x')})
    EXPECT_HAS(error_of(with_name(name), source_dir()), rule) << name;
  // the name is shown with bytes outside printable ASCII escaped
  EXPECT_HAS(error_of(with_name("\\377x"), source_dir()), "got \"\\xffx\"");
  EXPECT_HAS(error_of(with_name("/../../../escaped"), source_dir()), "got \"/../../../escaped\"");
}

TEST(ScenarioSize, EveryScenarioFileIsWithinTheBounds) {
  for (const char* name : {"sine", "circle", "sine_free", "circle_free"}) {
    const RunModel s = load_scenario_file(scenario_path(name));
    EXPECT_LT(initial_neighbours_per_agent(s), kMaxInitialNeighbours / 10) << name;
    EXPECT_NEAR(initial_neighbours_per_agent(s), 3.7, 0.05) << name;  // as the message says
  }
  EXPECT_NO_THROW(load_scenario_file(source_dir() / "tests/data/tiny.pbtxt"));
}

TEST(ScenarioSize, AMillionAgentsInA90mBoxIsRejected) {
  // Before: accepted; 5 steps took > 60 s and > 2 GB.
  EXPECT_HAS(error_of(replaced(sine_text(), "agents: 120", "agents: 1000000"), source_dir()),
             "agents must be >= 1 and <= 100000, got 1000000");
  EXPECT_HAS(error_of(replaced(sine_text(), "agents: 120", "agents: 100000"), source_dir()),
             "agents=100000 in initial_box [0, 90]^2 would start with about 3142 neighbours within r=9 per agent "
             "(at most 100; the reference scenarios have 3.7)");
  // the same agents in a box of the same density as the paper's are fine
  const std::string wide = replaced(replaced(sine_text(), "agents: 120", "agents: 100000"), "lo: 0 hi: 90", "lo: 0 hi: 2600");
  EXPECT_EQ(parse_scenario(wide, source_dir()).agents, 100000);
  // 3-D: a ball of r in a cube (the scenario parsed as 2-D, then changed)
  RunModel three = parse_scenario(sine_text(), source_dir());
  three.dimensions = 3;
  three.agents = 50000;
  try {
    check_initial_density(three);
    ADD_FAILURE() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_HAS(e.what(), "agents=50000 in initial_box [0, 90]^3 would start with about 209 neighbours");
  }
}

TEST(ScenarioSize, StepsAndAgentStepsAreBounded) {
  EXPECT_HAS(error_of(replaced(sine_text(), "duration: 8.5", "duration: 100000"), source_dir()),
             "duration / dt must be at most 10000000 steps, got 50000000");
  // 10,000 agents (in a box wide enough) for 200,000 steps: 2e9 agent-steps
  const std::string long_run = replaced(replaced(replaced(sine_text(), "agents: 120", "agents: 10000"),
                                                 "lo: 0 hi: 90", "lo: 0 hi: 900"),
                                        "duration: 8.5", "duration: 400");
  EXPECT_HAS(error_of(long_run, source_dir()), "agents x steps must be at most 1000000000");
  EXPECT_HAS(error_of(long_run, source_dir()), "got 10000 x 200000 = 2000000000");
  EXPECT_NO_THROW(check_run_size(10000, 1000));  // the engine benchmark's large case
  EXPECT_THROW(check_run_size(0, 1000), ScenarioError);
  EXPECT_THROW(check_run_size(10, 0), ScenarioError);
}

// A scenario in its own folder, with a replay target named `csv`.
struct ReplayFolder {
  std::filesystem::path dir;
  std::string scenario_with(const std::string& csv) const {
    const std::string target_line =
        "target { sine { origin { x: 50 y: 295 } velocity { x: 35 y: 0 } amplitude { x: 0 y: -35 } omega: 1 phase: 0 } }";
    return replaced(sine_text(), target_line, "target { replay { csv: \"" + csv + "\" } }");
  }
};

ReplayFolder replay_folder() {
  ReplayFolder f{scratch_dir() / "scenarios"};
  std::filesystem::create_directories(f.dir / "data");
  write_text(f.dir / "path.csv", "t,qx,qy\n0,0,0\n1,10,0\n");
  write_text(f.dir / "data/path.csv", "t,qx,qy\n0,0,0\n2,10,0\n");
  write_text(f.dir / "../outside.csv", "t,qx,qy\n0,0,0\n1,10,0\n");
  return f;
}

TEST(ScenarioReplay, AFileInsideTheScenariosFolderIsRead) {
  const ReplayFolder f = replay_folder();
  EXPECT_NEAR(parse_scenario(f.scenario_with("path.csv"), f.dir).target->position(0.5).x(), 5.0, 1e-12);
  EXPECT_NEAR(parse_scenario(f.scenario_with("data/path.csv"), f.dir).target->position(1).x(), 5.0, 1e-12);
  EXPECT_NEAR(parse_scenario(f.scenario_with("./data/path.csv"), f.dir).target->position(1).x(), 5.0, 1e-12);
  // load_scenario_file resolves against the scenario file's folder
  write_text(f.dir / "s.pbtxt", f.scenario_with("data/path.csv"));
  EXPECT_NEAR(load_scenario_file(f.dir / "s.pbtxt").target->position(1).x(), 5.0, 1e-12);
}

TEST(ScenarioReplay, AbsolutePathsAndDotDotAreRejected) {
  // Before: csv: "/etc/passwd" was read, and its first line shown in the error.
  const ReplayFolder f = replay_folder();
  const std::string rule = "target.replay.csv must be a path inside the scenario file's folder";
  for (const std::string csv : {"/etc/passwd", "/dev/zero", "../outside.csv", "data/../../outside.csv", ".."}) {
    const std::string e = error_of(f.scenario_with(csv), f.dir);
    EXPECT_HAS(e, rule) << csv;
    EXPECT_EQ(e.find("root:"), std::string::npos) << e;
  }
  EXPECT_HAS(error_of(f.scenario_with("/etc/passwd"), f.dir), "(relative, not absolute), got \"/etc/passwd\"");
  EXPECT_HAS(error_of(f.scenario_with("../outside.csv"), f.dir), "(no '..'), got \"../outside.csv\"");
}

TEST(ScenarioReplay, ASymbolicLinkOutOfTheFolderIsRejected) {
  const ReplayFolder f = replay_folder();
  std::filesystem::create_symlink("/etc/passwd", f.dir / "passwd.csv");
  std::filesystem::create_directory_symlink(f.dir.parent_path(), f.dir / "up");
  for (const char* csv : {"passwd.csv", "up/outside.csv"}) {
    const std::string e = error_of(f.scenario_with(csv), f.dir);
    EXPECT_HAS(e, "(it resolves outside it through a symbolic link)") << csv;
    EXPECT_EQ(e.find("root:"), std::string::npos) << e;
  }
}

TEST(ScenarioReplay, ErrorsInTheCsvDoNotShowItsContents) {
  const ReplayFolder f = replay_folder();
  write_text(f.dir / "secret.csv", "root:x:0:0:root:/root:/bin/bash\n");
  const std::string e = error_of(f.scenario_with("secret.csv"), f.dir);
  EXPECT_HAS(e, "header must be 't,qx,qy'; column 1 is not 't'");
  EXPECT_EQ(e.find("root:"), std::string::npos) << e;
}

}  // namespace
}  // namespace flocktrack::io
