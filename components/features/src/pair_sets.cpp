// Pair sets as data: BRIEF's fixed-seed tests (data/brief_pairs.inc, generated once by
// data/generate_brief_pairs.py) and the shipped GRIEF sets (data/grief_pairs.inc and
// data/grief_vote_pairs.inc, written by exabot_train_grief). Both are compiled in so descriptors never depend on files at run time.
#include "detectors.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "exabot/executor/atomic_file.hpp"

namespace exabot::features {
namespace {

constexpr PairTest kBriefPairs[] = {
#include "brief_pairs.inc"
};
constexpr PairTest kGriefPairs[] = {
#include "grief_pairs.inc"
};
constexpr PairTest kGriefVotePairs[] = {
#include "grief_vote_pairs.inc"
};
static_assert(sizeof(kBriefPairs) / sizeof(kBriefPairs[0]) == 512, "brief_pairs.inc must hold 512 tests");
static_assert(sizeof(kGriefPairs) / sizeof(kGriefPairs[0]) == 256, "grief_pairs.inc must hold 256 tests");
static_assert(sizeof(kGriefVotePairs) / sizeof(kGriefVotePairs[0]) == 256, "grief_vote_pairs.inc must hold 256 tests");

}  // namespace

PairSet brief_pairs(int bytes) {
  if (bytes != 16 && bytes != 32 && bytes != 64) {
    throw ConfigError("brief_pairs", "bytes = " + std::to_string(bytes) + " (must be 16, 32 or 64)");
  }
  return PairSet(kBriefPairs, kBriefPairs + bytes * 8);
}

PairSet grief_pairs_builtin() { return PairSet(std::begin(kGriefPairs), std::end(kGriefPairs)); }
PairSet grief_vote_pairs_builtin() { return PairSet(std::begin(kGriefVotePairs), std::end(kGriefVotePairs)); }

PairSet load_pair_set(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw PairSetError("pair set '" + path + "': cannot open for reading");
  PairSet set;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    for (char& c : line) {
      if (c == '{' || c == '}' || c == ',') c = ' ';
    }
    const auto slash = line.find("//");
    if (slash != std::string::npos) line.resize(slash);
    std::istringstream ls(line);
    int v[4];
    if (!(ls >> v[0])) continue;  // blank or comment line
    if (!(ls >> v[1] >> v[2] >> v[3])) {
      throw PairSetError("pair set '" + path + "' line " + std::to_string(line_no) + ": expected x1 y1 x2 y2");
    }
    for (int k = 0; k < 4; ++k) {
      if (v[k] < -kPairOffsetLimit || v[k] > kPairOffsetLimit) {
        throw PairSetError("pair set '" + path + "' line " + std::to_string(line_no) + ": offset " +
                           std::to_string(v[k]) + " outside +-" + std::to_string(kPairOffsetLimit));
      }
    }
    set.push_back({static_cast<std::int8_t>(v[0]), static_cast<std::int8_t>(v[1]), static_cast<std::int8_t>(v[2]),
                   static_cast<std::int8_t>(v[3])});
  }
  if (set.empty() || set.size() % 8 != 0) {
    throw PairSetError("pair set '" + path + "': " + std::to_string(set.size()) +
                       " tests (need a positive multiple of 8)");
  }
  return set;
}

void save_pair_set(const std::string& path, const PairSet& set) {
  std::string text = "// Evolved BRIEF pair set (GRIEF), written by exabot_train_grief. Data, not code.\n";
  for (const PairTest& t : set) {
    // Appended piecewise: GCC 12 flags "literal" + std::string temporaries (-Wrestrict, false positive).
    text.append("{").append(std::to_string(t.x1)).append(", ").append(std::to_string(t.y1)).append(", ");
    text.append(std::to_string(t.x2)).append(", ").append(std::to_string(t.y2)).append("},\n");
  }
  try {
    write_file_atomically(path, text);
  } catch (const FileWriteError& e) {
    throw PairSetError("pair set " + std::string(e.what()));
  }
}

std::unique_ptr<Extractor> make_pair_extractor(const PairSet& set, const std::string& name) {
  return std::make_unique<detail::PairExtractor>(set, name);
}

}  // namespace exabot::features
