// The parameter table (exabot_config): one declaration per field gives validation, typed and
// textual setting, descriptions and the README table. No DDS here.
#include <array>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "exabot/config/param_table.hpp"

namespace {

using exabot::ParamInfo;
using exabot::ParamValue;
using exabot::config::ConfigError;
using exabot::config::ParamTable;

enum class Method { kGraph, kQuickShift };

struct Inner {
  double gain = 0.5;
};

struct Demo {
  int stripes = 10;
  unsigned count = 3;
  float ratio = 0.8F;
  bool enabled = true;
  std::string name = "brief";
  std::array<double, 3> floors = {200.0, 200.0, 800.0};
  Method method = Method::kGraph;
  int kernel_px = 5;
  Inner inner;
};

const ParamTable<Inner>& inner_table() {
  static const auto t = ParamTable<Inner>().add("gain", [](auto& c) -> auto& { return c.gain; },
                                                ParamInfo("1/s", "a gain").above(0.0).at_most(1.0));
  return t;
}

const ParamTable<Demo>& demo_table() {
  static const auto t =
      ParamTable<Demo>()
          .add("stripes", [](auto& c) -> auto& { return c.stripes; }, {"", "stripes per pass", 2, 100})
          .add("count", [](auto& c) -> auto& { return c.count; }, ParamInfo("", "a count").at_least(1))
          .add("ratio", [](auto& c) -> auto& { return c.ratio; }, ParamInfo("", "ratio test").above(0.0).at_most(1.0))
          .add("enabled", [](auto& c) -> auto& { return c.enabled; }, {"", "on or off"})
          .add("name", [](auto& c) -> auto& { return c.name; }, ParamInfo("", "extractor").one_of({"brief", "grief"}))
          .add("floors", [](auto& c) -> auto& { return c.floors; }, {"deg^2, 1, 1", "H, S, V floors", 0.0, 1e5})
          .add_enum("method", [](auto& c) -> auto& { return c.method; },
                    std::vector<std::pair<std::string, Method>>{{"graph", Method::kGraph}, {"quickshift", Method::kQuickShift}},
                    {"", "segmentation method"})
          .add("kernel_px", [](auto& c) -> auto& { return c.kernel_px; }, {"px", "median kernel (odd)", 1, 15})
          .include("inner.", inner_table(), [](auto& c) -> auto& { return c.inner; })
          .check([](const Demo& c) {
            if (c.kernel_px % 2 == 0) throw ConfigError("kernel_px", "must be odd");
          });
  return t;
}

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.field() + " | " + e.reason();
  }
  return "no error";
}

TEST(ParamTable, GivenDefaults_WhenValidated_ThenTheyPass) {
  EXPECT_NO_THROW(demo_table().validate(Demo{}));
  EXPECT_EQ(demo_table().entries().size(), 9U);
}

TEST(ParamTable, GivenOutOfRangeFields_WhenValidated_ThenTheErrorNamesTheKeyAndTheRange) {
  Demo d;
  d.stripes = 1;
  EXPECT_EQ(field_of([&] { demo_table().validate(d); }), "stripes | value 1 is out of range [2, 100]");
  d = Demo{};
  d.ratio = 0.0F;
  EXPECT_EQ(field_of([&] { demo_table().validate(d); }), "ratio | value 0 is out of range (0, 1]");
  d = Demo{};
  d.inner.gain = 2.0;
  EXPECT_EQ(field_of([&] { demo_table().validate(d); }), "inner.gain | value 2 is out of range (0, 1]");
  d = Demo{};
  d.kernel_px = 4;
  EXPECT_EQ(field_of([&] { demo_table().validate(d); }), "kernel_px | must be odd");
}

TEST(ParamTable, GivenText_WhenSet_ThenTheFieldTakesTheTypedValue) {
  Demo d;
  demo_table().set_assignment(d, "stripes=20");
  demo_table().set_assignment(d, "ratio=1.0");
  demo_table().set_assignment(d, "enabled=false");
  demo_table().set_assignment(d, "floors=[1, 2, 3]");
  demo_table().set_assignment(d, "method=quickshift");
  demo_table().set_assignment(d, "inner.gain=0.25");
  EXPECT_EQ(d.stripes, 20);
  EXPECT_FLOAT_EQ(d.ratio, 1.0F);
  EXPECT_FALSE(d.enabled);
  EXPECT_EQ(d.floors, (std::array<double, 3>{1.0, 2.0, 3.0}));
  EXPECT_EQ(d.method, Method::kQuickShift);
  EXPECT_DOUBLE_EQ(d.inner.gain, 0.25);
}

TEST(ParamTable, GivenBadText_WhenSet_ThenTheErrorNamesTheKeyAndTheReason) {
  Demo d;
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "stripes=2x"); }), "stripes | expected int, got '2x'");
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "stripes=1"); }), "stripes | value 1 is out of range [2, 100]");
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "floors=[1, 2]"); }), "floors | expected 3 values, got 2");
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "name=orb"); }), "name | value 'orb' is not one of [brief, grief]");
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "method=slic"); }), "method | value 'slic' is not one of [graph, quickshift]");
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "nope=1"); }), "nope | unknown parameter");
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "count=-1"); }), "count | value -1 does not fit the field");
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "stripes"); }), "stripes | expected KEY=VALUE");
  EXPECT_EQ(field_of([&] { demo_table().set_assignment(d, "ratio=nan"); }), "ratio | expected double, got 'nan'");
}

TEST(ParamTable, GivenAnIntForADouble_WhenSet_ThenItIsTheSameNumber) {
  Demo d;
  demo_table().set(d, "inner.gain", ParamValue(int64_t{1}));
  EXPECT_DOUBLE_EQ(d.inner.gain, 1.0);
  EXPECT_EQ(field_of([&] { demo_table().set(d, "stripes", ParamValue(2.5)); }), "stripes | expected int, got double 2.5");
}

TEST(ParamTable, GivenTheTable_WhenDescribed_ThenDefaultsValuesAndRangesAreListed) {
  Demo d;
  d.stripes = 12;
  const auto decl = demo_table().describe(d);
  ASSERT_EQ(decl.size(), 9U);
  EXPECT_EQ(decl[0].name, "stripes");
  EXPECT_EQ(decl[0].type, "int");
  EXPECT_EQ(std::get<int64_t>(decl[0].default_value), 10);
  EXPECT_EQ(std::get<int64_t>(decl[0].value), 12);
  EXPECT_EQ(decl[5].type, "double[]");
  EXPECT_EQ(decl[5].info.size, 3U);
  const std::string md = exabot::config::markdown_table(decl);
  EXPECT_NE(md.find("| `stripes` | int | 10 | [2, 100] |  | stripes per pass |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `ratio` | double | 0.8 | (0, 1] |  | ratio test |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `count` | int | 3 | >= 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `method` | string | graph | [graph, quickshift] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `floors` | double[] | [200, 200, 800] | [0, 100000] | deg^2, 1, 1 |"), std::string::npos) << md;
}

TEST(ParamValueText, GivenIntegerAndDoubleRanges_WhenPrinted_ThenIntegersHaveNoDecimals) {
  EXPECT_EQ(exabot::param_range_text(ParamInfo("", "", 1, 4096), true), "[1, 4096]");
  EXPECT_EQ(exabot::param_range_text(ParamInfo("", "", 0.0, 0.5), false), "[0, 0.5]");
  EXPECT_EQ(exabot::param_range_text(ParamInfo("", "").above(0.0), false), "> 0");
  EXPECT_EQ(exabot::param_range_text(ParamInfo("", ""), false), "");
}

}  // namespace
