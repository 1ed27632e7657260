// read_file_capped: the one reader of scenario and CSV files, with a cap on
// their size (without it, /dev/zero as a scenario grew past 2 GB).
#include "flocktrack/io/read_file.hpp"

#include <gtest/gtest.h>

#include "flocktrack/io/scenario.hpp"
#include "flocktrack/io/state_csv.hpp"
#include "test_files.hpp"

namespace flocktrack::io {
namespace {

using namespace flocktrack::testing_files;

std::string error_of(const std::filesystem::path& path, std::size_t cap) {
  try {
    read_file_capped(path, cap, "test file");
  } catch (const InputFileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputFileError for " << path;
  return "";
}

TEST(ReadFileCapped, ReadsUpToTheCap) {
  const auto dir = scratch_dir();
  write_text(dir / "ten.txt", "0123456789");
  EXPECT_EQ(read_file_capped(dir / "ten.txt", 10, "test file"), "0123456789");
  EXPECT_EQ(read_file_capped(dir / "ten.txt", 1 << 20, "test file"), "0123456789");
  write_text(dir / "empty.txt", "");
  EXPECT_EQ(read_file_capped(dir / "empty.txt", 10, "test file"), "");
}

TEST(ReadFileCapped, OverTheCapIsAnErrorNamingTheFileAndTheCap) {
  const auto dir = scratch_dir();
  write_text(dir / "eleven.txt", "0123456789A");
  EXPECT_EQ(error_of(dir / "eleven.txt", 10),
            "test file '" + (dir / "eleven.txt").string() + "' is larger than 10 bytes, the cap of a test file");
  EXPECT_EQ(error_of("/dev/zero", std::size_t{1} << 20),
            "test file '/dev/zero' is larger than 1 MiB, the cap of a test file");
}

TEST(ReadFileCapped, MissingFileOrFolder) {
  const auto dir = scratch_dir();
  EXPECT_EQ(error_of(dir / "missing", 10), "cannot open test file '" + (dir / "missing").string() + "'");
  EXPECT_EQ(error_of(dir, 10), "cannot read test file '" + dir.string() + "': it is a folder");
}

TEST(ReadFileCapped, EveryReaderUsesIt) {
  // Before the cap: the scenario grew without bound, the CSV filled memory and then said "is empty".
  try {
    load_scenario_file("/dev/zero");
    ADD_FAILURE() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_HAS(e.what(), "scenario file '/dev/zero' is larger than 1 MiB, the cap of a scenario file");
  }
  try {
    read_state_csv("/dev/zero", 2);
    ADD_FAILURE() << "no CsvError";
  } catch (const CsvError& e) {
    EXPECT_HAS(e.what(), "state CSV '/dev/zero' is larger than 64 MiB, the cap of a state CSV");
  }
  try {
    read_target_csv("/dev/zero", 2);
    ADD_FAILURE() << "no CsvError";
  } catch (const CsvError& e) {
    EXPECT_HAS(e.what(), "target CSV '/dev/zero' is larger than 64 MiB, the cap of a target CSV");
  }
}

TEST(StateCsvErrors, NeverEchoTheFilesContents) {
  const auto dir = scratch_dir();
  const auto f = dir / "secret.csv";
  for (const char* text : {"root:x:0:0:root:/root:/bin/bash\n", "id,qx,qy,px,py\n0,1,hunter2,3,4\n",
                           "id,qx,qy,px,py\n0,1,2,3,4\nhunter2\n"}) {
    write_text(f, text);
    try {
      read_state_csv(f, 2);
      ADD_FAILURE() << "no CsvError for " << text;
    } catch (const CsvError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find("root:x"), std::string::npos) << what;
      EXPECT_EQ(what.find("hunter2"), std::string::npos) << what;
      EXPECT_HAS(what, f.string());
    }
  }
}

}  // namespace
}  // namespace flocktrack::io
