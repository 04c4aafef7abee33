// The parameter table (common/param_table.h): typed and checked sets, errors
// that name the key and the known ones, and text that reads back bit for bit.
#include "dexplore/common/param_table.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>

namespace dexplore {
namespace {

struct Motion {
  double speed_mps = 1.0;
  int beams = 360;
  template <class V>
  static void Fields(V&& v) {
    v("speed_mps", &Motion::speed_mps, "m/s", "top speed", Positive());
    v("beams", &Motion::beams, "count", "rays per scan", InRange(1, 4096));
  }
};

struct Mode {
  std::string name = "a";
  bool on = false;
  template <class V>
  static void Fields(V&& v) {
    v("name", &Mode::name, "", "which", OneOf({"a", "b c", "q\"\\"}, "a, 'b c' or q\"\\"));
    v("on", &Mode::on, "", "whether", Any());
  }
};

struct Config {
  uint64_t seed = 1;
  Motion motion;
  Mode mode;
  template <class V>
  void Groups(V&& v) {
    v("motion", motion);
    v("mode", mode);
  }
  ParamTable Table() {
    ParamTable t = TableOf(*this);
    t.Add("", "seed", seed, "", "stream");
    t.AddAlias("rng_seed", "seed");
    t.Ignore("world");
    return t;
  }
};

std::string Error(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParamTable, SetsTypedValuesAndChecksThemOnce) {
  Config c;
  ParamTable t = c.Table();
  t.Set("motion.speed_mps", int64_t{2});  // an integer for a double is fine
  EXPECT_EQ(c.motion.speed_mps, 2.0);
  t.Set("mode.on", true);
  EXPECT_TRUE(c.mode.on);
  EXPECT_EQ(Error([&] { t.Set("motion.beams", 2.5); }), "motion.beams must be an integer, got 2.5");
  EXPECT_EQ(Error([&] { t.Set("mode.on", int64_t{1}); }), "mode.on must be true or false, got 1");
  EXPECT_EQ(Error([&] { t.Set("mode.name", int64_t{1}); }), "mode.name must be a string, got 1");
  EXPECT_EQ(Error([&] { t.Set("motion.speed_mps", std::string("fast")); }),
            "motion.speed_mps must be a finite number, got 'fast'");
  EXPECT_EQ(Error([&] { t.Set("motion.speed_mps", -1.0); }), "motion.speed_mps must be positive (m/s), got -1");
  EXPECT_EQ(Error([&] { t.Set("motion.beams", int64_t{1} << 40); }),
            "motion.beams must be an integer in [-2147483648, 2147483647], got 1099511627776");
  EXPECT_EQ(Error([&] { t.Set("seed", int64_t{-1}); }), "seed must be a non-negative integer, got -1");
  EXPECT_EQ(c.motion.speed_mps, 2.0);  // a refused value leaves the field as it was
}

TEST(ParamTable, UnknownKeysNameTheKnownOnes) {
  Config c;
  ParamTable t = c.Table();
  EXPECT_EQ(Error([&] { t.Set("motion.sped", 1.0); }), "unknown parameter 'motion.sped'; known in [motion]: beams, speed_mps");
  EXPECT_EQ(Error([&] { t.Set("moton.speed_mps", 1.0); }),
            "unknown parameter group 'moton' (in 'moton.speed_mps'); known: motion, mode");
  EXPECT_EQ(Error([&] { t.Set("sed", int64_t{1}); }),
            "unknown key 'sed'; top-level keys are seed; parameters are group.name, with groups motion, mode");
}

TEST(ParamTable, TextReadsBackBitForBit) {
  Config c;
  ParamTable t = c.Table();
  t.Set("motion.speed_mps", 0.1 + 0.2);  // not a short decimal
  t.Set("mode.name", std::string("q\"\\"));
  t.Set("seed", int64_t{1} << 62);
  const std::string text = t.ToText();
  EXPECT_NE(text.find("speed_mps = 0.30000000000000004\n"), std::string::npos) << text;
  EXPECT_NE(text.find("[motion]"), std::string::npos) << text;
  EXPECT_EQ(text.find("rng_seed"), std::string::npos) << "an alias is never written";
  Config d;
  d.Table().FromText(text, "dump");
  EXPECT_EQ(d.motion.speed_mps, 0.1 + 0.2);
  EXPECT_EQ(d.mode.name, "q\"\\");
  EXPECT_EQ(d.seed, uint64_t{1} << 62);
  EXPECT_EQ(d.Table().ToText(), text);
  Config e;
  e.Table().SetText("motion.speed_mps", "3");  // an integer text for a double
  EXPECT_EQ(e.motion.speed_mps, 3.0);
}

TEST(ParamTable, FromTextReadsCommentsAliasesAndIgnoredGroupsAndNamesTheLine) {
  Config c;
  c.Table().FromText("rng_seed = 9  # the alias\n\n[world]\nanything = [1, 2]\n[mode]\nname = 'b c' # quoted\n"
                     "on = yes\n",
                     "f.toml");
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.mode.name, "b c");
  EXPECT_TRUE(c.mode.on);
  EXPECT_EQ(Error([&] { c.Table().FromText("[motion]\nbeams = many\n", "f.toml"); }),
            "f.toml:2: motion.beams: cannot read 'many' as an integer");
  EXPECT_EQ(Error([&] { c.Table().FromText("[motion\n", "f.toml"); }),
            "f.toml:1: a group header looks like [group], got '[motion'");
  EXPECT_EQ(Error([&] { c.Table().FromText("seed 3\n", "f.toml"); }), "f.toml:1: expected key = value, got 'seed 3'");
}

}  // namespace
}  // namespace dexplore
