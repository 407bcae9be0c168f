// exabot_param's text layer: VALUE read as `ros2 param set` reads it, the lines of `get` and
// `describe`, and dump shapes that read back with the value's type.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "param_text.hpp"

namespace prm = exabot::param;
using rcl_interfaces::msg::ParameterValue;

namespace {

TEST(ParseValue, GivenYamlTexts_ThenEachGetsTheTypeRos2ParamSetGivesIt) {
  struct Case {
    const char* text;
    uint8_t type;
  };
  for (const Case& c : std::vector<Case>{{"0.5", prm::kDouble},
                                         {"1e-3", prm::kDouble},
                                         {"-2", prm::kInteger},
                                         {"10", prm::kInteger},
                                         {"true", prm::kBool},
                                         {"False", prm::kBool},
                                         {"rgb8", prm::kString},
                                         {"'5'", prm::kString},
                                         {"12abc", prm::kString},
                                         {"[1, 2]", prm::kIntegerArray},
                                         {"[1.0, 2.5]", prm::kDoubleArray},
                                         {"[true, false]", prm::kBoolArray},
                                         {"[a, b]", prm::kStringArray},
                                         {"[1, 2.5]", prm::kString},  // mixed: the text
                                         {"{a: 1}", prm::kString},
                                         {"[1, 2", prm::kString}}) {
    EXPECT_EQ(prm::parse_value(c.text).type(), c.type) << c.text;
  }
  EXPECT_EQ(prm::parse_value("0.5").double_value(), 0.5);
  EXPECT_EQ(prm::parse_value("-2").integer_value(), -2);
  EXPECT_EQ(prm::parse_value("'5'").string_value(), "5");
  EXPECT_EQ(prm::parse_value("[1, 2.5]").string_value(), "[1, 2.5]");
  EXPECT_EQ(prm::parse_value("[a, b]").string_array_value(), (std::vector<std::string>{"a", "b"}));
}

TEST(FitTo, GivenAnIntegerForADoubleParameter_ThenItBecomesThatDoubleAndNothingElseChanges) {
  auto v = prm::fit_to(prm::parse_value("10"), prm::kDouble);
  EXPECT_EQ(v.type(), prm::kDouble);
  EXPECT_EQ(v.double_value(), 10.0);
  v = prm::fit_to(prm::parse_value("[1, 2]"), prm::kDoubleArray);
  EXPECT_EQ(v.type(), prm::kDoubleArray);
  EXPECT_EQ(v.double_array_value(), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(prm::fit_to(prm::parse_value("0.5"), prm::kInteger).type(), prm::kDouble);  // the server refuses it
  EXPECT_EQ(prm::fit_to(prm::parse_value("10"), prm::kString).type(), prm::kInteger);
  EXPECT_EQ(prm::fit_to(prm::parse_value("10"), prm::kNotSet).type(), prm::kInteger);
}

TEST(GetLine, GivenEachType_ThenTheLineIsRos2ParamGets) {
  EXPECT_EQ(prm::get_line(prm::parse_value("0.5")), "Double value is: 0.5");
  EXPECT_EQ(prm::get_line(prm::parse_value("2.0")), "Double value is: 2.0");
  EXPECT_EQ(prm::get_line(prm::parse_value("7")), "Integer value is: 7");
  EXPECT_EQ(prm::get_line(prm::parse_value("true")), "Boolean value is: True");
  EXPECT_EQ(prm::get_line(prm::parse_value("rgb8")), "String value is: rgb8");
  EXPECT_EQ(prm::get_line(prm::parse_value("[1, 2]")), "Integer values are: array('q', [1, 2])");
  EXPECT_EQ(prm::get_line(prm::parse_value("[1.0, 2.5]")), "Double values are: array('d', [1.0, 2.5])");
  EXPECT_EQ(prm::get_line(prm::parse_value("[a, b]")), "String values are: ['a', 'b']");
  EXPECT_EQ(prm::get_line(ParameterValue{}), "Parameter not set.");
  EXPECT_EQ(prm::format_double(1e-05), "1e-05");
  EXPECT_EQ(prm::format_double(0.1), "0.1");
}

TEST(DescribeBlock, GivenADescriptorWithARange_ThenTheBlockIsRos2ParamDescribes) {
  rcl_interfaces::msg::ParameterDescriptor d;
  d.name("rate_hz");
  d.type(prm::kDouble);
  d.description("frames per second [Hz]");
  rcl_interfaces::msg::FloatingPointRange r;
  r.from_value(0.1);
  r.to_value(240.0);
  d.floating_point_range().push_back(r);
  EXPECT_EQ(prm::describe_block(d),
            "Parameter name: rate_hz\n  Type: double\n  Description: frames per second [Hz]\n  Constraints:\n"
            "    Min value: 0.1\n    Max value: 240.0\n");
  rcl_interfaces::msg::ParameterDescriptor ro;
  ro.name("path");
  ro.type(prm::kString);
  ro.read_only(true);
  EXPECT_EQ(prm::describe_block(ro), "Parameter name: path\n  Type: string\n  Constraints:\n    Read only: true\n");
}

TEST(DumpText, GivenValuesOfEveryType_ThenEachShapeReadsBackWithTheSameTypes) {
  std::vector<prm::NamedValue> values{{"rate_hz", prm::parse_value("10.0")}, {"width", prm::parse_value("320")},
                                      {"loop", prm::parse_value("true")},    {"encoding", prm::parse_value("rgb8")},
                                      {"label", prm::parse_value("'42'")},   {"gains", prm::parse_value("[1.0, 2.0]")},
                                      {"names", prm::parse_value("['1', b]")}, {"unset", ParameterValue{}}};
  const std::string profile = prm::dump_text("/robot/image_source", values, prm::DumpFormat::profile);
  const YAML::Node p = YAML::Load(profile)["image_source"];
  ASSERT_TRUE(p.IsMap()) << profile;
  EXPECT_EQ(p.size(), 7u) << profile;  // "unset" left out
  EXPECT_EQ(p["rate_hz"].Scalar(), "10.0");
  EXPECT_EQ(p["width"].as<int>(), 320);
  EXPECT_TRUE(p["loop"].as<bool>());
  EXPECT_EQ(p["encoding"].Scalar(), "rgb8");
  EXPECT_EQ(p["label"].Tag(), "!") << profile;  // quoted: reads back as the string 42
  EXPECT_EQ(p["label"].Scalar(), "42");
  EXPECT_EQ(p["gains"].size(), 2u);
  EXPECT_EQ(p["names"][0].Tag(), "!");
  // Re-reading the dumped texts gives the same types.
  for (const auto& nv : values) {
    if (nv.value.type() == prm::kNotSet) continue;
    EXPECT_EQ(prm::parse_value(*prm::yaml_value(nv.value)).type(), nv.value.type()) << nv.name;
  }
  const std::string sets = prm::dump_text("/robot/image_source", values, prm::DumpFormat::set);
  EXPECT_NE(sets.find("--set=image_source.rate_hz=10.0\n"), std::string::npos) << sets;
  EXPECT_NE(sets.find("--set=image_source.label=\"42\"\n"), std::string::npos) << sets;
  const std::string ros2 = prm::dump_text("/robot/image_source", values, prm::DumpFormat::ros2);
  EXPECT_EQ(ros2.rfind("/robot/image_source:\n  ros__parameters:\n    encoding: rgb8\n", 0), 0u) << ros2;
  EXPECT_EQ(YAML::Load(ros2)["/robot/image_source"]["ros__parameters"]["width"].as<int>(), 320);
}

}  // namespace
