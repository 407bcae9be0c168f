// The parameter tables in the component READMEs are the ones the components declare: every
// `<!-- parameters: CLASS -->` ... `<!-- /parameters -->` block of a README.md under components/
// and robot_io/ must equal `exabot_executor --describe-class CLASS --markdown` line for line.
// tools/update_readme_params.sh rewrites the blocks after a declaration changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

[[maybe_unused]] const bool kDomainClaimed = (exabot::testing::claim_domain(), true);

const std::string kBegin = "<!-- parameters: ";
const std::string kEnd = "<!-- /parameters -->";

struct Block {
  std::string class_name;
  std::size_t first_line = 0;      // 1-based line of the opening marker
  std::vector<std::string> lines;  // from the opening to the closing marker, both included
  bool closed = false;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Every parameter block of a README's text, in order.
std::vector<Block> parameter_blocks(const std::string& text) {
  std::vector<Block> out;
  const auto lines = lines_of(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.rfind(kBegin, 0) != 0 || l.size() < kBegin.size() + 4 || l.compare(l.size() - 4, 4, " -->") != 0) continue;
    Block b;
    b.class_name = l.substr(kBegin.size(), l.size() - kBegin.size() - 4);
    b.first_line = i + 1;
    for (; i < lines.size(); ++i) {
      b.lines.push_back(lines[i]);
      if (lines[i] == kEnd) {
        b.closed = true;
        break;
      }
    }
    out.push_back(std::move(b));
  }
  return out;
}

// "" when the block is `generated`, else where and how they first differ.
std::string first_difference(const Block& b, const std::string& generated) {
  if (!b.closed) return "line " + std::to_string(b.first_line) + ": the block has no closing '" + kEnd + "'";
  const auto want = lines_of(generated);
  for (std::size_t i = 0; i < std::max(b.lines.size(), want.size()); ++i) {
    const std::string has = i < b.lines.size() ? b.lines[i] : "<end of block>";
    const std::string gives = i < want.size() ? want[i] : "<end of block>";
    if (has != gives) {
      return "line " + std::to_string(b.first_line + i) + ": README has '" + has + "', --describe-class gives '" +
             gives + "'";
    }
  }
  return "";
}

TEST(ReadmeParameterTables, GivenABlockThatDiffers_ThenTheFirstDifferingLineIsNamed) {
  const std::string readme =
      "# x\n\n<!-- parameters: exabot::x::X -->\n| parameter |\n|---|\n| `a` | 1 |\n<!-- /parameters -->\ntext\n";
  const auto blocks = parameter_blocks(readme);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].class_name, "exabot::x::X");
  EXPECT_EQ(blocks[0].first_line, 3u);
  const std::string same = "<!-- parameters: exabot::x::X -->\n| parameter |\n|---|\n| `a` | 1 |\n<!-- /parameters -->\n";
  EXPECT_EQ(first_difference(blocks[0], same), "");
  const std::string changed = "<!-- parameters: exabot::x::X -->\n| parameter |\n|---|\n| `a` | 2 |\n<!-- /parameters -->\n";
  EXPECT_EQ(first_difference(blocks[0], changed), "line 6: README has '| `a` | 1 |', --describe-class gives '| `a` | 2 |'");
  const std::string longer =
      "<!-- parameters: exabot::x::X -->\n| parameter |\n|---|\n| `a` | 1 |\n| `b` | 1 |\n<!-- /parameters -->\n";
  EXPECT_NE(first_difference(blocks[0], longer).find("line 7"), std::string::npos);
  const auto open = parameter_blocks("<!-- parameters: exabot::x::X -->\n| a |\n");
  ASSERT_EQ(open.size(), 1u);
  EXPECT_NE(first_difference(open[0], same).find("no closing"), std::string::npos);
}

TEST(ReadmeParameterTables, GivenTheComponentReadmes_ThenEveryBlockIsWhatTheClassDeclares) {
  const fs::path src = EXABOT_SOURCE_DIR;
  std::size_t checked = 0;
  for (const char* top : {"components", "robot_io"}) {
    for (const auto& e : fs::recursive_directory_iterator(src / top)) {
      if (!e.is_regular_file() || e.path().filename() != "README.md") continue;
      const std::string readme = fs::relative(e.path(), src).string();
      for (const auto& b : parameter_blocks(exabot::testing::read_file(e.path().string()))) {
        exabot::testing::Child c =
            exabot::testing::Child::spawn({EXABOT_EXECUTOR, "--describe-class", b.class_name, "--markdown"});
        ASSERT_EQ(c.wait(), 0) << readme << ": --describe-class " << b.class_name << ": " << c.err();
        const std::string diff = first_difference(b, c.out());
        EXPECT_EQ(diff, "") << readme << ": " << b.class_name << ", " << diff
                            << " (regenerate with tools/update_readme_params.sh)";
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 1u) << "no README under components/ or robot_io/ has a parameter block";
}

}  // namespace
