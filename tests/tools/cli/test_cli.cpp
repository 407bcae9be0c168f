// The tools' command-line layer (tools/cli): exit statuses, checked numbers, shared flag names,
// --set pairs and JSON results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "exabot/cli/cli.hpp"

namespace cli = exabot::cli;

namespace {

// An App writing into string streams; parse/run add argv[0].
class CliTest : public ::testing::Test {
 protected:
  cli::App app{"tool", "A test tool.", out_, err_};

  std::optional<int> parse(std::vector<std::string> args) {
    args.insert(args.begin(), "tool");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    return app.parse(static_cast<int>(argv.size()), argv.data());
  }
  int run(std::vector<std::string> args, const std::function<int()>& body) {
    args.insert(args.begin(), "tool");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    return app.run(static_cast<int>(argv.size()), argv.data(), body);
  }
  std::ostringstream out_, err_;
};

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST_F(CliTest, GivenHelpThenStatusZeroAndHelpOnStdout) {
  int frames = 3;
  cli::add_number(app.root(), "--frames", frames, "N", "frames per world");
  const auto status = parse({"--help"});
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, cli::kExitOk);
  EXPECT_NE(out_.str().find("--frames N"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("frames per world"), std::string::npos) << out_.str();
  EXPECT_EQ(err_.str(), "");
}

TEST_F(CliTest, GivenABadNumberThenStatusTwoAndOneLineNamingTheFlag) {
  int frames = 3;
  cli::add_number(app.root(), "--frames", frames, "N", "frames");
  const auto status = parse({"--frames", "12abc"});
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, cli::kExitUsage);
  EXPECT_EQ(err_.str(), "tool: --frames: '12abc' is not an integer (see --help)\n");
  EXPECT_EQ(frames, 3);
}

TEST_F(CliTest, GivenAValueOutsideTheRangeThenStatusTwoNamingTheFlagAndTheRange) {
  double slip = 0.0;
  cli::add_number(app.root(), "--slip", slip, "SIGMA", "slip")->check(cli::in_range(0.0, 0.5));
  EXPECT_EQ(parse({"--slip", "7"}), cli::kExitUsage);
  EXPECT_EQ(err_.str(), "tool: --slip: 7 is outside 0..0.5 (see --help)\n");
}

TEST_F(CliTest, GivenGoodValuesThenTheTargetsHoldThemAndParseGoesOn) {
  int frames = 3;
  double slip = 0.0;
  std::uint32_t domain = 0;
  cli::add_number(app.root(), "--frames", frames, "N", "frames");
  cli::add_number(app.root(), "--slip", slip, "SIGMA", "slip")->check(cli::in_range(-1.0, 1.0));
  cli::add_domain_flag(app.root(), domain);
  EXPECT_EQ(parse({"--frames=12", "--slip", "-0.25", "--domain", "+7"}), std::nullopt) << err_.str();
  EXPECT_EQ(frames, 12);
  EXPECT_DOUBLE_EQ(slip, -0.25);
  EXPECT_EQ(domain, 7U);
}

TEST_F(CliTest, GivenUnknownFlagsMissingValuesOrMissingRequiredFlagsThenStatusTwoOnOneLine) {
  std::string world;
  int frames = 0;
  app.root().add_option("--world", world, "world")->required();
  cli::add_number(app.root(), "--frames", frames, "N", "frames");
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--world", "w", "--bogus"},
                                               std::vector<std::string>{"--world", "w", "--frames"},
                                               std::vector<std::string>{"--frames", "2"},
                                               std::vector<std::string>{"--world", "w", "stray"}}) {
    err_.str("");
    EXPECT_EQ(parse(args), cli::kExitUsage) << args.back();
    EXPECT_EQ(count_lines(err_.str()), 1) << err_.str();
    EXPECT_EQ(err_.str().rfind("tool: ", 0), 0U) << err_.str();
  }
}

TEST_F(CliTest, GivenABodyThenRunMapsItsOutcomeToTheExitStatus) {
  EXPECT_EQ(run({}, [] { return 0; }), cli::kExitOk);
  EXPECT_EQ(run({}, []() -> int { throw cli::UsageError("--masks: not a directory"); }), cli::kExitUsage);
  EXPECT_EQ(err_.str(), "tool: --masks: not a directory (see --help)\n");
  err_.str("");
  EXPECT_EQ(run({}, []() -> int { throw std::runtime_error("cannot read 'x'"); }), cli::kExitFailed);
  EXPECT_EQ(err_.str(), "tool: cannot read 'x'\n");
}

TEST_F(CliTest, GivenAParseErrorThenRunDoesNotCallTheBody) {
  int frames = 0;
  cli::add_number(app.root(), "--frames", frames, "N", "frames");
  bool called = false;
  EXPECT_EQ(run({"--frames", "x"}, [&] { called = true; return 0; }), cli::kExitUsage);
  EXPECT_FALSE(called);
  EXPECT_EQ(run({"--help"}, [&] { called = true; return 0; }), cli::kExitOk);
  EXPECT_FALSE(called);
}

TEST_F(CliTest, GivenASubcommandThenItsHelpAndItsErrorsAreTheSubcommands) {
  double wait_s = 0;
  auto* hz = app.root().add_subcommand("hz", "message rate");
  app.root().require_subcommand(1);
  cli::add_number(*hz, "--wait-s", wait_s, "S", "wait for a writer");
  EXPECT_EQ(parse({"hz", "--help"}), cli::kExitOk);
  EXPECT_NE(out_.str().find("--wait-s S"), std::string::npos) << out_.str();
  EXPECT_EQ(parse({"hz", "--wait-s", "soon"}), cli::kExitUsage);
  EXPECT_NE(err_.str().find("--wait-s: 'soon' is not a number"), std::string::npos) << err_.str();
  err_.str("");
  EXPECT_EQ(parse({}), cli::kExitUsage);
  EXPECT_EQ(count_lines(err_.str()), 1) << err_.str();
}

TEST(Numbers, GivenTextsThenOnlyWholeFiniteNumbersOfTheTypeParse) {
  EXPECT_EQ(cli::parse_number<int>("42"), 42);
  EXPECT_EQ(cli::parse_number<int>("-42"), -42);
  EXPECT_EQ(cli::parse_number<int>("+1"), 1);
  EXPECT_EQ(cli::parse_number<double>("1e3"), 1000.0);
  EXPECT_EQ(cli::parse_number<double>("-0.5"), -0.5);
  EXPECT_EQ(cli::parse_number<std::uint64_t>("18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  for (const char* bad : {"", " 1", "1 ", "1.5", "1e3", "0x10", "abc", "12abc", "+-1", "++1", "2147483648"}) {
    EXPECT_EQ(cli::parse_number<int>(bad), std::nullopt) << bad;
  }
  for (const char* bad : {"-1", "18446744073709551616", "-0"}) {
    EXPECT_EQ(cli::parse_number<std::uint64_t>(bad), std::nullopt) << bad;
  }
  for (const char* bad : {"", "nan", "inf", "-inf", "1e999", "1,5", "0.5s", "."}) {
    EXPECT_EQ(cli::parse_number<double>(bad), std::nullopt) << bad;
  }
}

TEST(Numbers, GivenAListOfNumbersThenExactlyTheCountIsAccepted) {
  EXPECT_EQ(cli::parse_number_list<int>("--size", "320x240", 'x', 2, "WIDTHxHEIGHT"), (std::vector<int>{320, 240}));
  EXPECT_EQ(cli::parse_number_list<double>("--pose", "1,-2.5,90", ',', 3, "X,Y,YAW"),
            (std::vector<double>{1, -2.5, 90}));
  for (const char* bad : {"320x", "x240", "320x240x1", "320", "axb", ""}) {
    EXPECT_THROW(cli::parse_number_list<int>("--size", bad, 'x', 2, "WIDTHxHEIGHT"), cli::UsageError) << bad;
  }
  try {
    cli::parse_number_list<int>("--size", "320x", 'x', 2, "WIDTHxHEIGHT");
  } catch (const cli::UsageError& e) {
    EXPECT_STREQ(e.what(), "--size: '320x' is not WIDTHxHEIGHT");
  }
}

TEST_F(CliTest, GivenChoicesThenAnythingElseIsAUsageErrorListingThem) {
  std::string reader = "best_effort";
  std::vector<std::string> modes;
  cli::add_choice(app.root(), "--reader", reader, "KIND", "reader QoS", {"best_effort", "reliable"});
  cli::add_choice_list(app.root(), "--modes", modes, "LIST", "modes", {"a", "b", "c"});
  EXPECT_EQ(parse({"--reader", "reliable", "--modes", "c,a"}), std::nullopt) << err_.str();
  EXPECT_EQ(reader, "reliable");
  EXPECT_EQ(modes, (std::vector<std::string>{"c", "a"}));
  EXPECT_EQ(parse({"--reader", "fast"}), cli::kExitUsage);
  EXPECT_EQ(err_.str(), "tool: --reader: 'fast' is not one of best_effort, reliable (see --help)\n");
  err_.str("");
  EXPECT_EQ(parse({"--modes", "a,x"}), cli::kExitUsage);
  EXPECT_EQ(err_.str(), "tool: --modes: 'x' is not one of a, b, c (see --help)\n");
}

TEST_F(CliTest, GivenEverySharedFlagThenEachHasItsOneNameAndTheOldNamesAreGone) {
  std::string json, extractor = "star_brief", repeat, profile, report;
  int threads = 1, features = 1000, passes = 3;
  double duration_s = 0, rate_hz = 30;
  std::uint32_t domain = 0;
  std::uint64_t seed = 1;
  bool rerun = false, describe = false;
  std::vector<std::string> sets;
  auto& r = app.root();
  cli::add_json_flag(r, json);
  cli::add_threads_flag(r, threads);
  cli::add_features_flag(r, features);
  cli::add_extractor_flag(r, extractor, {"star_brief", "orb"});
  cli::add_duration_flag(r, duration_s);
  cli::add_rate_flag(r, rate_hz);
  cli::add_domain_flag(r, domain);
  cli::add_seed_flag(r, seed);
  cli::add_passes_flag(r, passes);
  cli::add_check_rerun_flag(r, rerun);
  cli::add_repeat_dir_flag(r, repeat);
  cli::add_profile_flag(r, profile);
  cli::add_describe_flag(r, describe);
  cli::add_set_flag(r, sets);
  cli::add_report_flag(r, report);
  std::set<std::string> added;
  for (const CLI::Option* o : r.get_options()) {
    if (o->get_name() != "--help") added.insert(o->get_name());
  }
  std::set<std::string> table;
  for (const cli::SharedFlag& f : cli::shared_flags()) table.insert(std::string(f.name));
  EXPECT_EQ(added, table);
  EXPECT_EQ(table, (std::set<std::string>{"--json", "--threads", "--features", "--extractor", "--duration-s",
                                          "--rate-hz", "--domain", "--seed", "--passes", "--check-rerun", "--report",
                                          "--repeat", "--profile", "--describe", "--set"}));
  for (const char* old : {"--max-features", "--descriptor", "--duration", "--seconds", "--repeats", "--hz"}) {
    err_.str("");
    EXPECT_EQ(parse({old, "1"}), cli::kExitUsage) << old;
  }
  // --repeat is a folder, --passes a count, --check-rerun a switch: three names, three meanings.
  EXPECT_EQ(parse({"--repeat", "data/season_01", "--passes", "5", "--check-rerun", "--features", "3000",
                   "--extractor", "orb", "--duration-s", "2.5", "--set", "a.b=1", "--set", "c=x=y"}),
            std::nullopt)
      << err_.str();
  EXPECT_EQ(repeat, "data/season_01");
  EXPECT_EQ(passes, 5);
  EXPECT_TRUE(rerun);
  EXPECT_EQ(features, 3000);
  EXPECT_EQ(extractor, "orb");
  EXPECT_DOUBLE_EQ(duration_s, 2.5);
  EXPECT_EQ(sets, (std::vector<std::string>{"a.b=1", "c=x=y"}));
  EXPECT_EQ(parse({"--passes", "zero"}), cli::kExitUsage);
  EXPECT_EQ(parse({"--threads", "0"}), cli::kExitUsage);
  EXPECT_EQ(parse({"--domain", "233"}), cli::kExitUsage);
  EXPECT_EQ(parse({"--extractor", "sift"}), cli::kExitUsage);
  EXPECT_EQ(parse({"--duration-s", "-1"}), cli::kExitUsage);
}

TEST(SharedFlags, GivenANameThatIsNotSharedThenLookUpThrows) {
  EXPECT_EQ(cli::shared_flag("--passes").value_name, "N");
  EXPECT_THROW(cli::shared_flag("--repeats"), std::out_of_range);
}

TEST_F(CliTest, GivenSetTextsThenPairsSplitAtTheFirstEqualsAndBadShapesAreUsageErrors) {
  const auto pairs = cli::parse_assignments({"model.coverage_fraction=0.2", "a=b=c", "k="});
  ASSERT_EQ(pairs.size(), 3U);
  EXPECT_EQ(pairs[0].key, "model.coverage_fraction");
  EXPECT_EQ(pairs[0].value, "0.2");
  EXPECT_EQ(pairs[1].key, "a");
  EXPECT_EQ(pairs[1].value, "b=c");
  EXPECT_EQ(pairs[2].value, "");
  EXPECT_THROW(cli::parse_assignments({"novalue"}), cli::UsageError);
  EXPECT_THROW(cli::parse_assignments({"=1"}), cli::UsageError);
  std::vector<std::string> sets;
  cli::add_set_flag(app.root(), sets);
  EXPECT_EQ(parse({"--set", "novalue"}), cli::kExitUsage);
  EXPECT_EQ(err_.str(), "tool: --set: 'novalue' is not KEY=VALUE (see --help)\n");
}

TEST(Json, GivenStringsWithQuotesControlsAndBadUtf8ThenTheFileIsValidEscapedJson) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("exabot_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  cli::OrderedJson j;
  j["topic"] = "/a\"b\\c\n";
  j["bad_utf8"] = std::string("x\xff" "y");
  j["nan"] = std::nan("");
  j["count"] = 3;
  cli::write_json(dir / "r.json", j);
  std::ifstream in(dir / "r.json");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find(R"("topic": "/a\"b\\c\n")"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find(R"("nan": null)"), std::string::npos) << text.str();
  EXPECT_LT(text.str().find("\"topic\""), text.str().find("\"count\""));  // insertion order
  const auto back = cli::Json::parse(text.str());
  EXPECT_EQ(back["topic"], "/a\"b\\c\n");
  EXPECT_EQ(back["count"], 3);
  EXPECT_THROW(cli::write_json(dir / "missing_folder" / "r.json", j), exabot::FileWriteError);
  std::filesystem::remove_all(dir);
}

TEST(Glossary, GivenTheToolsReadmeThenEverySharedFlagIsInItsGlossaryWithItsValueName) {
  std::ifstream in(std::string(EXABOT_SOURCE_DIR) + "/tools/README.md");
  ASSERT_TRUE(in) << "tools/README.md missing";
  std::stringstream text;
  text << in.rdbuf();
  for (const cli::SharedFlag& f : cli::shared_flags()) {
    std::string cell = "| `" + std::string(f.name);
    if (!f.value_name.empty()) cell += " " + std::string(f.value_name);
    cell += "` |";
    EXPECT_NE(text.str().find(cell), std::string::npos) << "glossary row missing: " << cell;
  }
}

}  // namespace
