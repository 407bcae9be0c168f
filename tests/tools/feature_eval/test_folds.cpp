// Fold selection of exabot_feature_eval's leave-one-location-out protocols: which locations and
// comparisons train and which are scored in each fold (exact sets).
#include <gtest/gtest.h>

#include "folds.hpp"

namespace exabot::feature_eval {
namespace {

// Three locations; images 0-1 at location 0, 2-3 at 1, 4 at 2; comparisons listed per location,
// interleaved so that a fold's sets are not contiguous ranges.
Dataset three_locations() {
  Dataset ds;
  ds.name = "test";
  ds.locations = {"location 1", "location 2", "location 3"};
  for (int loc : {0, 0, 1, 1, 2}) ds.images.push_back(Image{"img", loc, cv::Mat()});
  ds.comparisons = {
      {0, 1, 0, 1.0f},  // 0: location 0
      {2, 3, 1, 2.0f},  // 1: location 1
      {1, 0, 0, -1.0f}, // 2: location 0
      {4, 4, 2, 0.0f},  // 3: location 2
      {3, 2, 1, -2.0f}, // 4: location 1
  };
  return ds;
}

TEST(Folds, GivenThreeLocationsThenEachFoldHoldsOutExactlyOneLocation) {
  // GIVEN a data set of three locations
  const Dataset ds = three_locations();
  // WHEN the leave-one-location-out folds are made
  const std::vector<Fold> folds = leave_one_location_out(ds);
  // THEN fold l holds out location l, trains on the others and scores exactly l's comparisons
  ASSERT_EQ(folds.size(), 3U);
  EXPECT_EQ(folds[0].held, 0);
  EXPECT_EQ(folds[0].train_locations, (std::vector<int>{1, 2}));
  EXPECT_EQ(folds[0].train_comparisons, (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(folds[0].test_comparisons, (std::vector<int>{0, 2}));
  EXPECT_EQ(folds[1].held, 1);
  EXPECT_EQ(folds[1].train_locations, (std::vector<int>{0, 2}));
  EXPECT_EQ(folds[1].train_comparisons, (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(folds[1].test_comparisons, (std::vector<int>{1, 4}));
  EXPECT_EQ(folds[2].held, 2);
  EXPECT_EQ(folds[2].train_locations, (std::vector<int>{0, 1}));
  EXPECT_EQ(folds[2].train_comparisons, (std::vector<int>{0, 1, 2, 4}));
  EXPECT_EQ(folds[2].test_comparisons, (std::vector<int>{3}));
}

TEST(Folds, GivenAFoldThenNoImageOfTheHeldOutLocationIsOnTheTrainingSide) {
  const Dataset ds = three_locations();
  const Fold f = fold_without(ds, 1);
  std::vector<int> training_images;
  for (int i = 0; i < static_cast<int>(ds.images.size()); ++i) {
    if (f.trains_on_image(ds, i)) training_images.push_back(i);
  }
  EXPECT_EQ(training_images, (std::vector<int>{0, 1, 4}));
  // Training and scored comparisons partition the data set.
  EXPECT_EQ(f.train_comparisons.size() + f.test_comparisons.size(), ds.comparisons.size());
}

TEST(Folds, GivenALocationOutOfRangeThenFoldWithoutThrows) {
  const Dataset ds = three_locations();
  EXPECT_THROW(fold_without(ds, 3), std::out_of_range);
  EXPECT_THROW(fold_without(ds, -1), std::out_of_range);
}

TEST(Folds, GivenAnExcludedLocationNameThenTheOthersRemainInOrder) {
  const Dataset ds = three_locations();
  EXPECT_EQ(locations_except(ds, "location 2"), (std::vector<int>{0, 2}));
  EXPECT_EQ(locations_except(ds, "location 0"), (std::vector<int>{0, 1, 2})) << "no such location: all";
}

}  // namespace
}  // namespace exabot::feature_eval
