// The summary JSON writer.
#include "flocktrack/io/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace flocktrack::io {
namespace {

TEST(Json, DumpInOrder) {
  JsonObject j;
  j.string("name", "a\"b\\c\n").number("x", 0.1).integer("n", -3).boolean("ok", true).optional_integer("gap", std::nullopt)
      .optional_integer("count", 7).raw("list", "[1, 2]");
  EXPECT_EQ(j.dump(),
            "{\n"
            "  \"name\": \"a\\\"b\\\\c\\n\",\n"
            "  \"x\": 0.10000000000000001,\n"
            "  \"n\": -3,\n"
            "  \"ok\": true,\n"
            "  \"gap\": null,\n"
            "  \"count\": 7,\n"
            "  \"list\": [1, 2]\n"
            "}\n");
}

TEST(Json, IntegersAreAList) {
  JsonObject j;
  j.integers("none", {}).integers("ids", {3, -1, 120});
  EXPECT_EQ(j.compact(), "{\"none\": [], \"ids\": [3, -1, 120]}");
}

TEST(Json, NonFiniteIsNull) {
  EXPECT_EQ(JsonObject::format_number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(JsonObject::format_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(JsonObject::format_number(2.5), "2.5");
  // %.17g round-trips
  const double v = 1.0 / 3.0;
  EXPECT_EQ(std::stod(JsonObject::format_number(v)), v);
}

TEST(Json, QuoteControlCharacters) { EXPECT_EQ(JsonObject::quote(std::string("\x01\t", 2)), "\"\\u0001\\t\""); }

TEST(Json, SetRawAndMerge) {
  JsonObject a, b;
  a.integer("x", 1).integer("y", 2);
  b.integer("y", 20).integer("z", 30);
  a.merge(b);
  EXPECT_EQ(a.dump(0), "{\n\"x\": 1,\n\"y\": 20,\n\"z\": 30\n}\n");
}

}  // namespace
}  // namespace flocktrack::io
