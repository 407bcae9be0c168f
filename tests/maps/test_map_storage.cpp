#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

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
      {"format_version: 1", "format_version: 3"},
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
