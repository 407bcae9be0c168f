// path_follower_table(): the one declaration of every PathFollowerConfig field. Its defaults
// pass, every numeric entry refuses a value just outside its range with a ConfigError naming
// the key (through validate(), as the shell and the tools use it), and the cross-field rules
// and textual --set work.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "exabot/path_follower/config.hpp"

namespace exabot::path_follower {
namespace {

using Entry = config::ParamTable<PathFollowerConfig>::Entry;

// A value just outside the lower (`below` true) or upper bound of `e`, of the entry's type
// (for lists: the first element outside, the others at their default); false when that side
// is unbounded.
bool just_outside(const Entry& e, bool below, ParamValue& out) {
  const auto& bound = below ? e.info.min : e.info.max;
  if (!bound) return false;
  const bool open = below ? e.info.min_open : e.info.max_open;
  const double outward = below ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  const ParamValue d = e.get(PathFollowerConfig{});
  if (std::holds_alternative<int64_t>(d)) {
    const auto b = static_cast<int64_t>(*bound);
    out = open ? b : (below ? b - 1 : b + 1);
    return true;
  }
  const double x = open ? *bound : std::nextafter(*bound, outward);
  if (std::holds_alternative<double>(d)) {
    out = x;
    return true;
  }
  if (const auto* list = std::get_if<std::vector<double>>(&d)) {
    std::vector<double> v = *list;
    v.front() = x;
    out = v;
    return true;
  }
  ADD_FAILURE() << e.key << ": a bounded entry of an unexpected type";
  return false;
}

bool is_numeric(const ParamValue& v) {
  return std::holds_alternative<int64_t>(v) || std::holds_alternative<double>(v) ||
         std::holds_alternative<std::vector<double>>(v) || std::holds_alternative<std::vector<int64_t>>(v);
}

// GIVEN the table WHEN listed THEN it holds every field of PathFollowerConfig once, with a
// description (the keys path_eval's --set table and the shell's declarations had, together).
TEST(PathFollowerTable, GivenTheTable_ThenEveryFieldOnceWithADescription) {
  const std::vector<std::string> expected = {
      "frame.min_intensity_stddev", "horizon.enabled", "horizon.stripe_count", "horizon.erosion_size_px", "horizon.search_fraction",
      "horizon.row_in_stripe", "blur.median_kernel_px", "blur.passes", "segmentation.method",
      "segmentation.graph_k", "segmentation.graph_min_size_px", "segmentation.graph_grid_step",
      "segmentation.quickshift_sigma", "segmentation.quickshift_tau", "segmentation.quickshift_ratio",
      "model.roi_width_fraction", "model.roi_height_fraction", "model.roi_bottom_margin_fraction",
      "model.coverage_fraction", "model.keep_best_if_none_covers", "model.group_min_variance",
      "model.classify_min_variance", "model.group_threshold", "model.classify_threshold",
      "model.saturation_weighted_hue", "contour.opening_diameter_fraction", "contour.fill_holes",
      "contour.require_roi_contact", "contour.min_area_fraction", "control.alpha", "control.beta",
      "control.row_step_px", "entrance.bottom_band_fraction", "entrance.min_area_fraction",
      "entrance.confirm_roi_fraction", "entrance.confirm_frames"};
  std::vector<std::string> keys;
  for (const auto& e : path_follower_table().entries()) {
    keys.push_back(e.key);
    EXPECT_FALSE(e.info.description.empty()) << e.key;
  }
  EXPECT_EQ(keys, expected);
  const auto* step = path_follower_table().find("segmentation.graph_grid_step");
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->info.unit, "") << "a subsampling factor, not px";
}

// GIVEN the struct's defaults WHEN each entry is checked and the whole config validated
// THEN all pass.
TEST(PathFollowerTable, GivenDefaults_ThenEveryEntryAndTheRulesPass) {
  const PathFollowerConfig d;
  for (const auto& e : path_follower_table().entries()) {
    EXPECT_EQ(param_check(e.get(d), e.info), "") << e.key;
  }
  EXPECT_NO_THROW(d.validate());
}

// GIVEN one numeric field just outside its range (stored without the range check, as a program
// could write the struct) WHEN the config is validated THEN ConfigError naming that key; and
// the same value through the table's set() is refused with the key too.
TEST(PathFollowerTable, GivenEachNumericFieldJustOutsideItsRange_ThenConfigErrorNamesTheKey) {
  int checked = 0;
  for (const auto& e : path_follower_table().entries()) {
    if (!is_numeric(e.get(PathFollowerConfig{}))) continue;
    EXPECT_TRUE(e.info.min || e.info.max) << e.key << ": a number without a range";
    for (const bool below : {true, false}) {
      ParamValue bad;
      if (!just_outside(e, below, bad)) continue;
      ++checked;
      PathFollowerConfig c;
      e.set(c, bad);
      try {
        c.validate();
        ADD_FAILURE() << e.key << " = " << param_to_string(bad) << " passed validate()";
      } catch (const ConfigError& err) {
        EXPECT_EQ(err.field(), e.key) << param_to_string(bad) << ": " << err.what();
      }
      PathFollowerConfig fresh;
      try {
        path_follower_table().set(fresh, e.key, bad);
        ADD_FAILURE() << e.key << " = " << param_to_string(bad) << " passed set()";
      } catch (const ConfigError& err) {
        EXPECT_EQ(err.field(), e.key) << err.what();
      }
    }
  }
  EXPECT_GE(checked, 40) << "both bounds of about 25 numeric entries";
}

// GIVEN the bound itself of a closed range WHEN set THEN accepted (the check is not off by one).
TEST(PathFollowerTable, GivenClosedBounds_ThenAccepted) {
  PathFollowerConfig c;
  EXPECT_NO_THROW(path_follower_table().set(c, "horizon.erosion_size_px", int64_t{15}));
  EXPECT_NO_THROW(path_follower_table().set(c, "segmentation.graph_k", 1e5));
  EXPECT_NO_THROW(path_follower_table().set(c, "model.classify_min_variance", std::vector<double>{0.0, 1e5, 12000.0}));
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.model.classify_min_variance[2], 12000.0);
}

// GIVEN the cross-field rules WHEN broken THEN ConfigError naming the key, also from the
// section's own validate().
TEST(PathFollowerTable, GivenCrossFieldRulesBroken_ThenConfigErrorNamesTheKey) {
  PathFollowerConfig even;
  even.blur.median_kernel_px = 4;
  try {
    even.validate();
    FAIL() << "an even median kernel passed";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "blur.median_kernel_px");
    EXPECT_EQ(e.reason(), "must be odd");
  }
  EXPECT_THROW(even.blur.validate(), ConfigError);

  PathFollowerConfig tall;
  tall.model.roi_height_fraction = 0.8;
  tall.model.roi_bottom_margin_fraction = 0.3;
  try {
    tall.validate();
    FAIL() << "ROI height 0.8 + margin 0.3 passed";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "model.roi_height_fraction");
  }
  tall.model.roi_bottom_margin_fraction = 0.2;  // exactly the frame
  EXPECT_NO_THROW(tall.validate());
}

TEST(PathFollowerTable, GivenASectionsOwnValidate_ThenItNamesTheFullKey) {
  SegmentationConfig s;
  s.quickshift_tau = 0.0;
  try {
    s.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "segmentation.quickshift_tau");
  }
}

// GIVEN `--set KEY=VALUE` text (exabot_path_eval) WHEN applied THEN typed fields change;
// unknown keys, bad text and unknown method names are refused naming the key.
TEST(PathFollowerTable, GivenSetAssignments_ThenFieldsChangeOrTheKeyIsNamed) {
  const auto& t = path_follower_table();
  PathFollowerConfig c;
  t.set_assignment(c, "segmentation.method=quickshift");
  t.set_assignment(c, "model.classify_min_variance=400,300,12000");
  t.set_assignment(c, "horizon.erosion_size_px=7");
  t.set_assignment(c, "contour.fill_holes=false");
  EXPECT_EQ(c.segmentation.method, SegmentationMethod::kQuickShift);
  EXPECT_EQ(c.model.classify_min_variance[1], 300.0);
  EXPECT_EQ(c.model.classify_min_variance[2], 12000.0);
  EXPECT_EQ(c.horizon.erosion_size_px, 7);
  EXPECT_FALSE(c.contour.fill_holes);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"segmentation.method=opencv", "segmentation.method"},
      {"model.classify_min_variance=400,300", "model.classify_min_variance"},
      {"blur.passes=two", "blur.passes"},
      {"horizon.erosion_size_px=16", "horizon.erosion_size_px"},
      {"model.no_such_field=1", "model.no_such_field"}};
  for (const auto& [assignment, key] : bad) {
    try {
      t.set_assignment(c, assignment);
      ADD_FAILURE() << assignment << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), key) << e.what();
    }
  }
}

}  // namespace
}  // namespace exabot::path_follower
