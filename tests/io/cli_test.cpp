// The shared command-line parser.
#include "flocktrack/io/cli.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

namespace flocktrack::io {
namespace {

CommandLine make() {
  CommandLine cl("prog", "does things");
  cl.option("scenario", "FILE", "the scenario")
      .option("law", "LAW", "the law", "multi")
      .option("steps", "K", "steps")
      .option("gain", "G", "a gain")
      .flag("verbose", "talk");
  return cl;
}

bool parse(CommandLine& cl, std::vector<const char*> args) { return cl.parse(static_cast<int>(args.size()), args.data()); }

TEST(CommandLine, ValuesDefaultsFlags) {
  CommandLine cl = make();
  ASSERT_TRUE(parse(cl, {"--scenario", "a.pbtxt", "--steps=12", "--verbose", "--gain", "1.5"}));
  EXPECT_EQ(cl.get("scenario"), "a.pbtxt");
  EXPECT_EQ(cl.get("law"), "multi");  // default
  EXPECT_FALSE(cl.has("law"));
  EXPECT_TRUE(cl.has("scenario"));
  EXPECT_EQ(cl.get_int("steps", 1, 100), 12);
  EXPECT_EQ(cl.get_double("gain"), 1.5);
  EXPECT_TRUE(cl.flag_set("verbose"));
  EXPECT_EQ(cl.get_optional("nothing"), std::nullopt);
}

TEST(CommandLine, Help) {
  CommandLine cl = make();
  ::testing::internal::CaptureStdout();
  EXPECT_FALSE(parse(cl, {"--scenario", "x", "--help"}));
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("usage: prog [options]"), std::string::npos);
  EXPECT_NE(out.find("--law LAW"), std::string::npos);
  EXPECT_NE(out.find("(default: multi)"), std::string::npos);
}

TEST(CommandLine, Errors) {
  {
    CommandLine cl = make();
    EXPECT_THROW(parse(cl, {"--bogus", "1"}), UsageError);
  }
  {
    CommandLine cl = make();
    EXPECT_THROW(parse(cl, {"--scenario"}), UsageError);  // missing value
  }
  {
    CommandLine cl = make();
    EXPECT_THROW(parse(cl, {"stray"}), UsageError);
  }
  {
    CommandLine cl = make();
    EXPECT_THROW(parse(cl, {"--verbose=1"}), UsageError);
  }
  CommandLine cl = make();
  ASSERT_TRUE(parse(cl, {"--steps", "12x", "--gain", "nan"}));
  try {
    cl.get_int("steps", 1, 100);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--steps must be an integer, got '12x'");
  }
  try {
    cl.get_double("gain");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--gain must be a finite number, got 'nan'");
  }
  EXPECT_THROW(cl.get("scenario"), UsageError);  // required, no default
  CommandLine range = make();
  ASSERT_TRUE(parse(range, {"--steps", "0"}));
  try {
    range.get_int("steps", 1, 100);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--steps must be in [1, 100], got 0");
  }
}

TEST(CommandLine, Seconds) {
  CommandLine cl("prog", "waits");
  cl.option("timeout", "SECONDS", "how long", "2.5");
  ASSERT_TRUE(parse(cl, {}));
  EXPECT_EQ(cl.get_seconds("timeout"), std::chrono::milliseconds(2500));
  for (const char* bad : {"0", "-1", "86401", "inf", "x"}) {
    CommandLine c("prog", "waits");
    c.option("timeout", "SECONDS", "how long");
    ASSERT_TRUE(parse(c, {"--timeout", bad}));
    EXPECT_THROW(c.get_seconds("timeout"), UsageError) << bad;
  }
  CommandLine zero("prog", "waits");
  zero.option("timeout", "SECONDS", "how long");
  ASSERT_TRUE(parse(zero, {"--timeout", "0"}));
  try {
    zero.get_seconds("timeout");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--timeout must be > 0 and <= 86400 seconds, got 0");
  }
}

}  // namespace
}  // namespace flocktrack::io

TEST(CommandLine, SecondsTextPrintsDefaultsAsTheParserReadsThem) {
  using std::chrono::milliseconds;
  EXPECT_EQ(flocktrack::io::seconds_text(milliseconds(120000)), "120");
  EXPECT_EQ(flocktrack::io::seconds_text(milliseconds(5000)), "5");
  EXPECT_EQ(flocktrack::io::seconds_text(milliseconds(500)), "0.5");
  EXPECT_EQ(flocktrack::io::seconds_text(milliseconds(1250)), "1.25");
}
