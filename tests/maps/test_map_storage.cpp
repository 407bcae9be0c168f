#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include "exabot/maps/landmark_file.hpp"
#include "exabot/maps/map_storage.hpp"

namespace exabot::maps {
namespace {
namespace fs = std::filesystem;

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A map of two landmark segments around a path-following edge, landmarks drawn from a
// seeded generator so that every field takes non-trivial values.
TopologicalMap make_map(std::size_t landmarks_per_segment, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> px(0.0F, 1024.0F);
  std::uniform_int_distribution<int> byte(0, 255);
  TopologicalMap map("star_brief32");
  for (int s = 0; s < 2; ++s) {
    LandmarkSegment segment;
    segment.azimuth_rad = s == 0 ? 0.0 : -1.25;
    segment.length_m = 7.03 + s;
    for (std::size_t i = 0; i < landmarks_per_segment; ++i) {
      Landmark l;
      for (auto& b : l.descriptor) b = static_cast<std::uint8_t>(byte(rng));
      l.count = 1 + static_cast<std::uint32_t>(i % 17);
      l.first_position = {px(rng), px(rng) * 0.375F};
      l.last_position = {px(rng), px(rng) * 0.375F};
      l.first_distance_m = segment.length_m * static_cast<double>(i) / (2.0 * static_cast<double>(landmarks_per_segment));
      l.last_distance_m = l.first_distance_m + 0.1 * static_cast<double>(i % 5);
      segment.landmarks.push_back(l);
    }
    map.append_edge(std::move(segment));
    if (s == 0) map.append_edge(PathFollowingEdge{12.5, {{"max_speed_mps", 0.3}, {"roi_width", 0.5}}});
  }
  return map;
}

class MapStorageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("exabot_maps_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(MapStorageTest, GivenMapWithBothEdgeKindsWhenSavedAndLoadedThenItIsIdentical) {
  const TopologicalMap map = make_map(50, 1);
  save_map(map, dir_);
  const TopologicalMap loaded = load_map(dir_);
  EXPECT_EQ(loaded, map);
  EXPECT_EQ(loaded.descriptor_type(), "star_brief32");
  ASSERT_EQ(loaded.chain().size(), 3U);
  const auto& path = std::get<PathFollowingEdge>(loaded.edge(loaded.chain()[1]).kind);
  EXPECT_DOUBLE_EQ(path.parameters.at("max_speed_mps"), 0.3);
}

// Two descriptor channels (e.g. BRIEF and GRIEF): format version 2, one landmark file per
// channel and segment.
TopologicalMap make_two_channel_map(std::size_t landmarks_per_segment, unsigned seed) {
  TopologicalMap one = make_map(landmarks_per_segment, seed);
  TopologicalMap map;
  map.set_descriptor_types({"star_brief32", "star_grief_vote32"});
  for (EdgeId id : one.chain()) {
    EdgeKind kind = one.edge(id).kind;
    if (auto* segment = std::get_if<LandmarkSegment>(&kind)) {
      std::vector<Landmark> second = segment->landmarks;
      for (Landmark& l : second) l.descriptor[0] ^= 0xFF;  // other descriptors, same positions
      second.pop_back();                                    // and another count
      segment->extra_channels.push_back(std::move(second));
    }
    map.append_edge(std::move(kind));
  }
  return map;
}

TEST_F(MapStorageTest, GivenTwoDescriptorChannelsWhenSavedAndLoadedThenBothAreIdenticalInVersionTwo) {
  const TopologicalMap map = make_two_channel_map(20, 5);
  save_map(map, dir_);
  const TopologicalMap loaded = load_map(dir_);
  EXPECT_EQ(loaded, map);
  EXPECT_EQ(loaded.descriptor_types(), (std::vector<std::string>{"star_brief32", "star_grief_vote32"}));
  const auto& segment = std::get<LandmarkSegment>(loaded.edge(loaded.chain()[0]).kind);
  ASSERT_EQ(segment.extra_channels.size(), 1U);
  EXPECT_EQ(segment.extra_channels[0].size(), 19U);
  const auto bytes = read_bytes(dir_ / kIndexFileName);
  const std::string text(bytes.begin(), bytes.end());
  EXPECT_NE(text.find("format_version: 2"), std::string::npos) << text;
  EXPECT_NE(text.find("descriptor_types: [star_brief32, star_grief_vote32]"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(dir_ / "edge_0_c1.g1.lmk"));
  // A second save replaces both channels' files (new generation, old ones removed).
  save_map(map, dir_);
  EXPECT_FALSE(fs::exists(dir_ / "edge_0_c1.g1.lmk"));
  EXPECT_TRUE(fs::exists(dir_ / "edge_0_c1.g2.lmk"));
  EXPECT_EQ(load_map(dir_), map);
}

TEST_F(MapStorageTest, GivenAOneChannelMapThenItIsStillWrittenAsVersionOne) {
  save_map(make_map(4, 6), dir_);
  const auto bytes = read_bytes(dir_ / kIndexFileName);
  const std::string text(bytes.begin(), bytes.end());
  EXPECT_NE(text.find("format_version: 1"), std::string::npos) << "older builds must still read it";
  EXPECT_EQ(text.find("descriptor_types"), std::string::npos);
  EXPECT_EQ(text.find("channels"), std::string::npos);
}

TEST(TopologicalMapChannels, GivenASegmentWithTheWrongNumberOfChannelsThenItIsRefused) {
  TopologicalMap map;
  map.set_descriptor_types({"star_brief32", "star_grief32"});
  EXPECT_THROW(map.append_edge(LandmarkSegment{0.0, 1.0, {}, {}}), MapError) << "no second channel";
  EXPECT_TRUE(map.nodes().empty()) << "nothing added";
  EXPECT_NO_THROW(map.append_edge(LandmarkSegment{0.0, 1.0, {}, {{}}}));
  EXPECT_THROW(map.set_descriptor_types({"star_brief32"}), MapError) << "the segment holds two channels";
  EXPECT_THROW(map.set_descriptor_types({"a", "a"}), MapError);
  EXPECT_THROW(map.set_descriptor_types({}), MapError);
}

TEST_F(MapStorageTest, GivenSavedMapThenIndexIsHumanReadableYamlWithSegmentSummary) {
  save_map(make_map(7, 2), dir_);
  const auto bytes = read_bytes(dir_ / kIndexFileName);
  const std::string text(bytes.begin(), bytes.end());
  for (const char* expected : {"format_version: 1", "descriptor_type: star_brief32", "azimuth_rad: -1.25",
                               "length_m: 7.0300000000000002", "landmark_count: 7", "kind: path_following"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << "missing '" << expected << "' in\n" << text;
  }
}

TEST_F(MapStorageTest, GivenEmptySegmentAndEmptyMapWhenRoundTrippedThenIdentical) {
  TopologicalMap map;
  save_map(map, dir_);
  EXPECT_EQ(load_map(dir_), map);
  map.append_edge(LandmarkSegment{0.1, 0.0, {}});
  save_map(map, dir_);
  EXPECT_EQ(load_map(dir_), map);
}

TEST_F(MapStorageTest, GivenEveryByteOfTheIndexFlippedWhenLoadingThenFormatErrorNamesTheIndex) {
  save_map(make_map(3, 3), dir_);
  const fs::path index = dir_ / kIndexFileName;
  const auto original = read_bytes(index);
  for (std::size_t i = 0; i < original.size(); ++i) {
    auto corrupted = original;
    corrupted[i] ^= (i % 2 == 0) ? 0x01 : 0x80;
    write_bytes(index, corrupted);
    try {
      (void)load_map(dir_);
      ADD_FAILURE() << "byte " << i << " of the index flipped was not detected";
    } catch (const MapFormatError& e) {
      EXPECT_EQ(e.file(), index) << "byte " << i << ": " << e.what();
    }
  }
  write_bytes(index, original);
  EXPECT_NO_THROW((void)load_map(dir_));
}

TEST_F(MapStorageTest, GivenEveryByteOfALandmarkFileFlippedWhenLoadingThenFormatErrorNamesThatFile) {
  save_map(make_map(4, 4), dir_);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir_)) {
    if (e.path().extension() == ".lmk") files.push_back(e.path());
  }
  ASSERT_EQ(files.size(), 2U);
  for (const fs::path& file : files) {
    const auto original = read_bytes(file);
    ASSERT_EQ(original.size(), kLandmarkHeaderBytes + 4 * kLandmarkRecordBytes + kLandmarkTrailerBytes);
    for (std::size_t i = 0; i < original.size(); ++i) {
      auto corrupted = original;
      corrupted[i] ^= 0x10;
      write_bytes(file, corrupted);
      try {
        (void)load_map(dir_);
        ADD_FAILURE() << file << " byte " << i << " flipped was not detected";
      } catch (const MapFormatError& e) {
        EXPECT_EQ(e.file(), file) << e.what();
      }
    }
    write_bytes(file, original);
  }
  EXPECT_NO_THROW((void)load_map(dir_));
}

TEST(LandmarkFile, GivenRecordCorruptedWhenDecodingThenErrorNamesFileAndRecord) {
  std::vector<Landmark> landmarks(6);
  for (std::size_t i = 0; i < landmarks.size(); ++i) landmarks[i].count = static_cast<std::uint32_t>(i + 1);
  const auto bytes = encode_landmarks(landmarks);
  EXPECT_EQ(decode_landmarks(bytes, "x.lmk"), landmarks);
  for (std::size_t record = 0; record < landmarks.size(); ++record) {
    auto corrupted = bytes;
    corrupted[kLandmarkHeaderBytes + record * kLandmarkRecordBytes + 33] ^= 0x04;  // inside k
    try {
      (void)decode_landmarks(corrupted, "x.lmk");
      ADD_FAILURE() << "record " << record << " corruption not detected";
    } catch (const MapFormatError& e) {
      EXPECT_EQ(e.record(), static_cast<long>(record));
      EXPECT_EQ(e.file(), fs::path("x.lmk"));
      EXPECT_NE(std::string(e.what()).find("record " + std::to_string(record)), std::string::npos);
    }
  }
}

TEST(LandmarkFile, GivenTruncatedOrExtendedFileWhenDecodingThenSizeErrorBeforeAnyRecord) {
  const auto bytes = encode_landmarks(std::vector<Landmark>(3));
  for (std::size_t size : {std::size_t{0}, std::size_t{10}, bytes.size() - 1, bytes.size() + 1}) {
    auto changed = bytes;
    changed.resize(size, 0);
    EXPECT_THROW((void)decode_landmarks(changed, "x.lmk"), MapFormatError) << "size " << size;
  }
}

TEST(LandmarkFile, GivenKnownInputThenCrc32MatchesTheStandardCheckValue) {
  const std::string check = "123456789";  // the CRC-32/IEEE check value is 0xCBF43926
  EXPECT_EQ(crc32(std::span(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())), 0xCBF43926U);
}

TEST_F(MapStorageTest, GivenMissingDirectoryOrFileWhenLoadingThenIoErrorNamesTheFile) {
  EXPECT_THROW((void)load_map(dir_), MapIoError);
  save_map(make_map(2, 5), dir_);
  for (const auto& e : fs::directory_iterator(dir_)) {
    if (e.path().extension() == ".lmk") {
      fs::remove(e.path());
      try {
        (void)load_map(dir_);
        FAIL() << "missing landmark file not reported";
      } catch (const MapIoError& err) {
        EXPECT_EQ(err.file(), e.path());
      }
      break;
    }
  }
}

// Rewrites the index with a valid checksum after `edit`, to reach the checks behind it.
void edit_index(const fs::path& dir, const std::string& from, const std::string& to) {
  const auto bytes = read_bytes(dir / kIndexFileName);
  std::string text(bytes.begin(), bytes.end());
  text = text.substr(0, text.rfind("# crc32: "));
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  char line[32];
  std::snprintf(line, sizeof line, "# crc32: %08x\n",
                crc32(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size())));
  text += line;
  write_bytes(dir / kIndexFileName, std::vector<std::uint8_t>(text.begin(), text.end()));
}

TEST_F(MapStorageTest, GivenVersionTwoIndexEditsThenTheChannelFieldsAreChecked) {
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"descriptor_types: [star_brief32, star_grief_vote32]", "descriptor_types: [star_grief_vote32, star_brief32]"},
      {"descriptor_types: [star_brief32, star_grief_vote32]", "descriptor_typez: [star_brief32, star_grief_vote32]"},
      {"{descriptor_type: star_grief_vote32, landmark_count: 19", "{descriptor_type: star_orb32, landmark_count: 19"},
      {"landmark_count: 19", "landmark_count: 18"},
  };
  for (const auto& [from, to] : edits) {
    fs::remove_all(dir_);
    save_map(make_two_channel_map(20, 7), dir_);
    edit_index(dir_, from, to);
    EXPECT_THROW((void)load_map(dir_), MapFormatError) << to;
  }
}

TEST_F(MapStorageTest, GivenValidChecksumButWrongContentWhenLoadingThenFieldIsNamed) {
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"format_version: 1", "format_version: 4"},
      {"descriptor_bytes: 32", "descriptor_bytes: 64"},
      {"landmark_count: 2", "landmark_count: 3"},
      {"kind: path_following", "kind: teleport"},
      {"azimuth_rad: -1.25", "azimuth_rad: many"},
  };
  for (const auto& [from, to] : edits) {
    fs::remove_all(dir_);
    save_map(make_map(2, 6), dir_);
    edit_index(dir_, from, to);
    try {
      (void)load_map(dir_);
      ADD_FAILURE() << "edit '" << to << "' not rejected";
    } catch (const MapFormatError& e) {
      const std::string what = e.what();
      const std::string key = to.substr(0, to.find(':'));
      EXPECT_TRUE(what.find(key) != std::string::npos || what.find("records") != std::string::npos ||
                  what.find("kind") != std::string::npos)
          << what;
    }
  }
}

TEST_F(MapStorageTest, GivenCrashDuringSecondSaveThenTheFirstMapStillLoads) {
  const TopologicalMap first = make_map(5, 7);
  save_map(first, dir_);
  // Simulate a save killed after writing new-generation landmark files and a temporary index:
  // neither is referenced by the durable index.
  write_bytes(dir_ / "edge_0.g99.lmk", {1, 2, 3});
  write_bytes(dir_ / "map.yaml.tmp", {'x'});
  EXPECT_EQ(load_map(dir_), first);
  // The next save uses a newer generation, cleans up the leftovers and older files.
  const TopologicalMap second = make_map(3, 8);
  save_map(second, dir_);
  EXPECT_EQ(load_map(dir_), second);
  std::size_t lmk_files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    if (e.path().extension() == ".lmk") {
      ++lmk_files;
      EXPECT_NE(e.path().filename().string().find(".g100."), std::string::npos) << e.path();
    }
  }
  EXPECT_EQ(lmk_files, 2U);
}

// ---- format version 3: the path edges' appearance and end azimuth (issue 13) --------------

// A path-follower model of `elements` Gaussians whose numbers use all 53 bits (random doubles),
// plus the edges of the valid ranges.
std::vector<PathGaussian> make_appearance(std::size_t elements, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<PathGaussian> model;
  for (std::size_t i = 0; i < elements; ++i) {
    PathGaussian g;
    g.weight = 1.0 + unit(rng) * 5000.0;
    g.mean_hsv = {unit(rng) * 360.0, unit(rng) * 255.0, unit(rng) * 255.0};
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) {
        const double v = r == c ? unit(rng) * 900.0 : (unit(rng) - 0.5) * 100.0;
        g.cov_hsv[static_cast<std::size_t>(3 * r + c)] = v;
        g.cov_hsv[static_cast<std::size_t>(3 * c + r)] = v;
      }
    }
    model.push_back(g);
  }
  if (!model.empty()) {
    model[0].mean_hsv[0] = std::nextafter(360.0, 0.0);  // the largest hue below 360
    model[0].weight = std::numeric_limits<double>::denorm_min();
    model[0].cov_hsv[0] = 0.0;
  }
  return model;
}

TopologicalMap make_hybrid_map(std::size_t channels, unsigned seed) {
  TopologicalMap map = channels == 1 ? make_map(6, seed) : make_two_channel_map(6, seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  PathFollowingEdge with_all{3.25, {{"max_speed_mps", 0.25}}, make_appearance(3, seed), angle(rng)};
  PathFollowingEdge azimuth_only{0.1, {}, {}, std::numbers::pi};
  PathFollowingEdge appearance_only{1.0 / 3.0, {}, make_appearance(kMaxPathGaussians, seed + 1), std::nullopt};
  PathFollowingEdge plain{2.0, {}};
  for (auto* path : {&with_all, &azimuth_only, &appearance_only, &plain}) map.append_edge(*path);
  return map;
}

std::string index_text(const fs::path& dir) {
  const auto bytes = read_bytes(dir / kIndexFileName);
  return {bytes.begin(), bytes.end()};
}

TEST_F(MapStorageTest, GivenPathEdgesWithAppearanceOrEndAzimuthThenVersionThreeRoundTripsEveryBit) {
  for (std::size_t channels : {1U, 2U}) {
    for (unsigned seed : {11U, 12U, 13U}) {
      fs::remove_all(dir_);
      const TopologicalMap map = make_hybrid_map(channels, seed);
      save_map(map, dir_);
      EXPECT_EQ(load_map(dir_), map) << channels << " channels, seed " << seed;
      const std::string text = index_text(dir_);
      for (const char* expected : {"format_version: 3", "appearance: [{weight: ", "mean_hsv: [", "cov_hsv: [",
                                   "end_azimuth_rad: 3.141592653589793", "descriptor_types: [star_brief32"}) {
        EXPECT_NE(text.find(expected), std::string::npos) << "missing '" << expected << "' in\n" << text;
      }
      EXPECT_EQ(text.find("channels:") != std::string::npos, channels == 2) << text;
    }
  }
}

TEST_F(MapStorageTest, GivenPathEdgesWithoutTheNewFieldsThenTheOlderVersionsAreWritten) {
  TopologicalMap one = make_map(3, 20);
  one.append_edge(PathFollowingEdge{1.0, {}, {}, std::nullopt});
  save_map(one, dir_);
  EXPECT_NE(index_text(dir_).find("format_version: 1"), std::string::npos);
  EXPECT_EQ(index_text(dir_).find("appearance"), std::string::npos);
  EXPECT_EQ(index_text(dir_).find("end_azimuth_rad"), std::string::npos);
  fs::remove_all(dir_);
  save_map(make_two_channel_map(3, 21), dir_);
  EXPECT_NE(index_text(dir_).find("format_version: 2"), std::string::npos);
}

TEST_F(MapStorageTest, GivenTheNewKeysInAVersionOneOrTwoIndexThenTheyAreRefused) {
  for (const char* older : {"format_version: 1", "format_version: 2"}) {
    for (const bool keep_appearance : {true, false}) {
      fs::remove_all(dir_);
      TopologicalMap map = make_map(2, 22);
      map.append_edge(keep_appearance ? PathFollowingEdge{1.0, {}, make_appearance(1, 3), std::nullopt}
                                      : PathFollowingEdge{1.0, {}, {}, 0.5});
      save_map(map, dir_);
      edit_index(dir_, "format_version: 3", older);
      try {
        (void)load_map(dir_);
        ADD_FAILURE() << older << " with the new keys loaded";
      } catch (const MapFormatError& e) {
        EXPECT_EQ(e.file(), dir_ / kIndexFileName);
        EXPECT_NE(std::string(e.what()).find(keep_appearance ? "'appearance'" : "'end_azimuth_rad'"),
                  std::string::npos)
            << e.what();
      }
    }
  }
}

TEST_F(MapStorageTest, GivenVersionThreeIndexEditsThenTheAppearanceFieldsAreChecked) {
  // Each edit keeps the checksum valid and breaks one field of the one appearance element.
  PathGaussian g;
  g.weight = 2.0;
  g.mean_hsv = {10.0, 20.0, 30.0};
  g.cov_hsv = {4.0, 1.0, 0.0, 1.0, 9.0, 0.0, 0.0, 0.0, 16.0};
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"weight: 2", "weight: 0"},
      {"weight: 2", "weight: many"},
      {"weight: 2,", "weigth: 2,"},
      {"mean_hsv: [10, 20, 30]", "mean_hsv: [10, 20]"},
      {"mean_hsv: [10, 20, 30]", "mean_hsv: [360, 20, 30]"},
      {"mean_hsv: [10, 20, 30]", "mean_hsv: [-1, 20, 30]"},
      {"mean_hsv: [10, 20, 30]", "mean_hsv: [.nan, 20, 30]"},
      {"cov_hsv: [4, 1, 0, 1,", "cov_hsv: [4, 2, 0, 1,"},
      {"cov_hsv: [4, 1,", "cov_hsv: [-4, 1,"},
      {"cov_hsv: [4, 1, 0,", "cov_hsv: [4, 1, x,"},
      {"cov_hsv: [4, 1, 0,", "cov_hsv: [4, 1, 0, 0,"},
      {"appearance: [{", "appearance: [7, {"},
      {"end_azimuth_rad: 0.5", "end_azimuth_rad: 4"},
      {"end_azimuth_rad: 0.5", "end_azimuth_rad: east"},
  };
  for (const auto& [from, to] : edits) {
    fs::remove_all(dir_);
    TopologicalMap map;
    map.append_edge(PathFollowingEdge{1.0, {}, {g}, 0.5});
    save_map(map, dir_);
    ASSERT_EQ(load_map(dir_), map);
    edit_index(dir_, from, to);
    try {
      (void)load_map(dir_);
      ADD_FAILURE() << "edit '" << to << "' not rejected";
    } catch (const MapFormatError& e) {
      EXPECT_EQ(e.file(), dir_ / kIndexFileName) << e.what();
    }
  }
}

// ---- file_crc32 (issue 15): the CRC of each landmark file's content -----------------------

std::map<std::string, std::string> indexed_crcs(const fs::path& dir) {
  std::map<std::string, std::string> crcs;  // file name -> file_crc32
  std::istringstream in(index_text(dir));
  std::string line, file;
  while (std::getline(in, line)) {
    if (const auto at = line.find("file: "); at != std::string::npos) {
      file = line.substr(at + 6, line.find_first_of(",}", at) - (at + 6));  // block or flow style
    }
    if (const auto at = line.find("file_crc32: "); at != std::string::npos) crcs[file] = line.substr(at + 12, 8);
  }
  return crcs;
}

std::string hex(std::uint32_t v) {
  char text[9];
  std::snprintf(text, sizeof text, "%08x", v);
  return text;
}

std::vector<fs::path> landmark_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".lmk") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(LandmarkFile, GivenTwoFilesOfTheSameCountThenACrcOverTheirBytesAgreesButThePayloadCrcDiffers) {
  // Why file_crc32 is not the CRC of the file's bytes: every block ends in its own CRC, so the
  // CRC register after each block is the same whatever the block held.
  std::vector<Landmark> a(5), b(5);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i].count = static_cast<std::uint32_t>(i + 1);
    b[i].count = static_cast<std::uint32_t>(i + 7);
    b[i].descriptor[3] = 0x5A;
  }
  const auto fa = encode_landmarks(a);
  const auto fb = encode_landmarks(b);
  ASSERT_EQ(fa.size(), fb.size());
  ASSERT_NE(fa, fb);
  const auto body = [](const std::vector<std::uint8_t>& f) { return std::span(f.data(), f.size() - kLandmarkTrailerBytes); };
  EXPECT_EQ(crc32(fa), kCrc32Residue);
  EXPECT_EQ(crc32(fb), kCrc32Residue);
  EXPECT_EQ(crc32(body(fa)), crc32(body(fb))) << "all but the trailer: the record count only";
  EXPECT_NE(landmark_payload_crc32(fa), landmark_payload_crc32(fb));
  // The payload CRC leaves out exactly the checksum fields.
  std::uint32_t expected = crc32(std::span(fa.data(), 20));
  for (std::size_t r = 0; r < a.size(); ++r) {
    expected = crc32(std::span(fa.data() + kLandmarkHeaderBytes + r * kLandmarkRecordBytes, 68), expected);
  }
  EXPECT_EQ(landmark_payload_crc32(fa), expected);
  // Two records swapped: each record, the header and the trailer still check out; the payload
  // CRC does not.
  auto swapped = fa;
  std::swap_ranges(swapped.begin() + kLandmarkHeaderBytes, swapped.begin() + kLandmarkHeaderBytes + kLandmarkRecordBytes,
                   swapped.begin() + kLandmarkHeaderBytes + kLandmarkRecordBytes);
  EXPECT_NO_THROW((void)decode_landmarks(swapped, "x.lmk")) << "the file's own checks miss it";
  EXPECT_NE(landmark_payload_crc32(swapped), landmark_payload_crc32(fa));
}

TEST_F(MapStorageTest, GivenSavedMapThenEachFileCrcIsThePayloadCrcAndDiffersBetweenFiles) {
  save_map(make_two_channel_map(5, 30), dir_);
  const auto crcs = indexed_crcs(dir_);
  ASSERT_EQ(crcs.size(), 4U) << "two segments, two channels";
  std::set<std::string> distinct;
  for (const auto& [name, crc] : crcs) {
    EXPECT_EQ(crc, hex(landmark_payload_crc32(read_bytes(dir_ / name)))) << name;
    EXPECT_NE(crc, hex(kCrc32Residue)) << name;
    distinct.insert(crc);
  }
  EXPECT_EQ(distinct.size(), 4U);
}

TEST_F(MapStorageTest, GivenALandmarkFileReplacedByAnotherIntactOneOrItsRecordsReorderedThenTheIndexCrcCatchesIt) {
  // Two segments with as many landmarks: the files have the same size and each is intact on its
  // own; before issue 15 the index could not tell them apart.
  for (const bool reorder : {false, true}) {
    fs::remove_all(dir_);
    save_map(make_map(4, 31), dir_);
    const std::vector<fs::path> files = landmark_files(dir_);
    ASSERT_EQ(files.size(), 2U);
    if (reorder) {
      auto bytes = read_bytes(files[0]);
      std::swap_ranges(bytes.begin() + kLandmarkHeaderBytes, bytes.begin() + kLandmarkHeaderBytes + kLandmarkRecordBytes,
                       bytes.begin() + kLandmarkHeaderBytes + 2 * kLandmarkRecordBytes);
      write_bytes(files[0], bytes);
    } else {
      fs::copy_file(files[1], files[0], fs::copy_options::overwrite_existing);
    }
    try {
      (void)load_map(dir_);
      ADD_FAILURE() << (reorder ? "reordered records" : "a swapped landmark file") << " loaded";
    } catch (const MapFormatError& e) {
      EXPECT_EQ(e.file(), files[0]) << e.what();
      EXPECT_NE(e.reason().find("payload checksum"), std::string::npos) << e.what();
    }
  }
}

TEST_F(MapStorageTest, GivenAnIndexWrittenBeforeTheCrcFixThenItLoadsAndCorruptionIsStillFound) {
  // Before issue 15 every file_crc32 was the residue 2144df1c (the CRC of the whole file).
  const TopologicalMap map = make_map(2, 32);
  save_map(map, dir_);
  for (const auto& [name, crc] : indexed_crcs(dir_)) edit_index(dir_, "file_crc32: " + crc, "file_crc32: 2144df1c");
  ASSERT_EQ(indexed_crcs(dir_).begin()->second, "2144df1c");
  EXPECT_EQ(load_map(dir_), map);
  const fs::path file = dir_ / indexed_crcs(dir_).begin()->first;
  const auto original = read_bytes(file);
  for (std::size_t i = 0; i < original.size(); ++i) {
    auto corrupted = original;
    corrupted[i] ^= 0x01;
    write_bytes(file, corrupted);
    EXPECT_THROW((void)load_map(dir_), MapFormatError) << "byte " << i;
  }
  // A wrong value that is not the residue is refused.
  write_bytes(file, original);
  EXPECT_EQ(load_map(dir_), map);
  edit_index(dir_, "file_crc32: 2144df1c", "file_crc32: 2144df1d");
  EXPECT_THROW((void)load_map(dir_), MapFormatError);
}

TEST_F(MapStorageTest, GivenASavedMapThenTheIndexSummaryNamesVersionGenerationAndEachSegmentsFiles) {
  save_map(make_two_channel_map(3, 40), dir_);
  save_map(make_two_channel_map(3, 40), dir_);
  const MapIndexSummary summary = read_index_summary(dir_);
  EXPECT_EQ(summary.format_version, 2U);
  EXPECT_EQ(summary.generation, 2U);
  ASSERT_EQ(summary.landmark_files.size(), 2U) << "the path edge has no files";
  EXPECT_EQ(summary.landmark_files.at(0), (std::vector<std::string>{"edge_0.g2.lmk", "edge_0_c1.g2.lmk"}));
  EXPECT_EQ(summary.landmark_files.at(2), (std::vector<std::string>{"edge_2.g2.lmk", "edge_2_c1.g2.lmk"}));
  for (const auto& [edge, files] : summary.landmark_files) {
    for (const std::string& f : files) EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  }
  auto bytes = read_bytes(dir_ / kIndexFileName);
  bytes[10] ^= 0x01;
  write_bytes(dir_ / kIndexFileName, bytes);
  EXPECT_THROW((void)read_index_summary(dir_), MapFormatError);
}

TEST_F(MapStorageTest, GivenInvalidMapWhenSavingThenNothingIsWritten) {
  TopologicalMap map;
  map.add_node();
  map.insert_edge(Edge{0, 0, 0, PathFollowingEdge{1.0, {}}});
  // Break an invariant behind the API's back: validate() on save must catch it.
  std::get<PathFollowingEdge>(map.edge(0).kind).length_m = -1.0;
  EXPECT_THROW(save_map(map, dir_), MapError);
  EXPECT_FALSE(fs::exists(dir_ / kIndexFileName));
}

}  // namespace
}  // namespace exabot::maps
