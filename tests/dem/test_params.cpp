// The parameter dictionary: what a getter takes, and what it refuses with the value's place.
#include <gtest/gtest.h>

#include "dem/dem_error.h"
#include "dem/params.h"

namespace {

dem::Params one(const std::string& key, double value) {
  dem::Params p("s.json: /insert/0");
  dem::ParamValue v;
  v.value = value;
  v.where = "s.json: /insert/0/" + key;
  p.set(key, v);
  return p;
}

std::string whole(double value, long long min = 1, long long max = 1000) {
  try {
    return std::to_string(one("count", value).whole_number("count", 10, min, max));
  } catch (const dem::DemError& e) {
    return e.what();
  }
}

}  // namespace

// A count was read as a double and cast: 2.5 clumps became 2, 1e20 overflowed the int (into
// INT_MIN, "no clumps of -2147483648 spheres"), and a seed of -1 wrapped to 2^64 - 1.
TEST(Params, AWholeNumberIsTakenOnlyWhenItIsWholeAndInItsRange) {
  EXPECT_EQ(whole(7), "7");
  EXPECT_EQ(whole(1), "1");
  EXPECT_EQ(whole(1000), "1000");
  const std::string refused = "s.json: /insert/0/count: must be a whole number from 1 to 1000";
  for (double bad : {2.5, 0.0, -3.0, 1001.0, 1e20, -1e20}) EXPECT_EQ(whole(bad), refused) << bad;
  // Up to 2^53, every whole number a double holds.
  EXPECT_EQ(whole(9007199254740992.0, 0, 9007199254740992LL), "9007199254740992");
  // Absent, the fallback; present as a name, a type error at its place.
  EXPECT_EQ(dem::Params("x").whole_number("count", 10, 1, 1000), 10);
  dem::Params named("s.json");
  dem::ParamValue v;
  v.value = std::string("ten");
  v.where = "s.json: /count";
  named.set("count", v);
  EXPECT_THROW(named.whole_number("count", 10, 1, 1000), dem::DemError);
}
