#include "report.hpp"

#include "voting.hpp"

#include <charconv>
#include <cstdio>
#include <iostream>
#include <map>

#include "exabot/cli/flags.hpp"

namespace exabot::feature_eval {
namespace {

struct Thesis {
  double correct, incorrect, failure;
};
// Thesis Table 6.2 (histogram voting) and Table 6.1 (epipolar, BRIEF only), percent of 660.
const std::map<std::string, Thesis> kThesisHistogram = {
    {"star+brief", {68.7, 1.0, 30.1}}, {"sift+sift", {45.4, 0.1, 54.3}},   {"usurf+usurf", {35.1, 0.2, 64.4}},
    {"star+star", {20.1, 0.5, 79.1}},  {"brisk+brisk", {31.6, 0.0, 68.2}}, {"orb+orb", {34.3, 0.4, 65.1}}};
const std::map<std::string, Thesis> kThesisEpipolar = {{"star+brief", {43.7, 25.2, 30.8}}};

// The value of fmt(v) as a number (what the JSON had before: one decimal).
double one_decimal(double v) { return cli::parse_double(fmt(v)).value_or(v); }

double pct_of(int part, int whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }

}  // namespace

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

double json_number(float v) {
  char b[32];
  const auto res = std::to_chars(b, b + sizeof b, v);
  return cli::parse_double(std::string_view(b, static_cast<std::size_t>(res.ptr - b))).value_or(v);
}

cli::OrderedJson tally_json(const Tally& t) {
  return {{"comparisons", t.total()},
          {"correct", one_decimal(t.pct(t.correct))},
          {"incorrect", one_decimal(t.pct(t.incorrect))},
          {"failure", one_decimal(t.pct(t.failure))}};
}

cli::OrderedJson result_json(const Dataset& ds, const RunResult& r, const Options& o) {
  cli::OrderedJson j;
  j["dataset"] = ds.name;
  j["detector"] = r.detector;
  j["descriptor"] = r.descriptor;
  j["method"] = r.method;
  j["features"] = r.features;
  j["tolerance_px"] = json_number(o.tolerance_px);
  j["comparisons"] = r.total.total();
  j["total"] = tally_json(r.total);
  cli::OrderedJson per_location = cli::OrderedJson::array();
  for (std::size_t l = 0; l < r.per_location.size(); ++l) {
    cli::OrderedJson entry{{"location", ds.locations[l]}};
    const cli::OrderedJson tally = tally_json(r.per_location[l]);
    for (const auto& [key, value] : tally.items()) entry[key] = value;
    per_location.push_back(std::move(entry));
  }
  j["per_location"] = std::move(per_location);
  j["ms_per_image"] = one_decimal(r.ms_per_image);
  j["ratio"] = json_number(o.vote.ratio);
  j["e"] = o.e;
  if (!r.note.empty()) j["note"] = r.note;
  for (const auto& [key, value] : r.extra.items()) j[key] = value;
  if (r.threshold) {
    const ThresholdTally& t = *r.threshold;
    auto side = [](const ThresholdSide& s) {
      return cli::OrderedJson{{"comparisons", s.comparisons},
                              {"correct", s.correct},
                              {"incorrect", s.incorrect},
                              {"no_mode", s.no_mode},
                              {"correct_pct", one_decimal(s.pct(s.correct))},
                              {"incorrect_pct", one_decimal(s.pct(s.incorrect))},
                              {"no_mode_pct", one_decimal(s.pct(s.no_mode))}};
    };
    j["threshold"] = {{"value", t.threshold},
                      {"accept", "confidence >= value"},
                      {"origin", r.threshold_origin},
                      {"accepted", side(t.accepted)},
                      {"rejected", side(t.rejected)},
                      {"correct_accepted_pct", one_decimal(pct_of(t.accepted.correct, t.correct()))},
                      {"wrong_rejected_pct",
                       one_decimal(pct_of(t.rejected.incorrect + t.rejected.no_mode, t.wrong()))}};
  }
  if (!r.by_features.empty()) {
    cli::OrderedJson by = cli::OrderedJson::array();
    for (const auto& [n, pct] : r.by_features) by.push_back({{"features", n}, {"correct", one_decimal(pct)}});
    j["by_features"] = std::move(by);
  }
  return j;
}

cli::OrderedJson results_json(const Dataset& ds, const std::vector<RunResult>& results, const Options& o) {
  if (results.size() == 1) return result_json(ds, results[0], o);
  cli::OrderedJson all = cli::OrderedJson::array();
  for (const RunResult& r : results) all.push_back(result_json(ds, r, o));
  return {{"results", std::move(all)}};
}

void print_table(const Dataset& ds, const std::vector<RunResult>& results, const Options& o) {
  std::cout << "Dataset " << ds.name << ", " << results.front().total.total() << " comparisons, method " << o.method
            << ", " << o.features << " features, tolerance " << o.tolerance_px << " px, ratio " << o.vote.ratio << ", e "
            << o.e << "\n";
  if (!results.front().note.empty()) std::cout << "Calibrated per fold: " << results.front().note << "\n";
  if (o.method == "vote") {
    std::cout << "Vote: ratio " << o.vote.ratio << ", weight exponent " << weight_exponent_of(o.vote)
              << ", vertical bin " << o.vote.vertical_bin_width_px << " px, CLAHE " << o.clahe << "/" << o.clahe_tiles << ", confidence "
              << o.confidence << ", training incorrect <= " << o.max_train_incorrect_pct << " %"
              << (o.two_way_px >= 0.0f ? ", two-way within " + std::to_string(o.two_way_px) + " px" : std::string())
              << "\n";
  }
  std::cout << "\n";
  std::cout << "| Detector | Descriptor | Correct % | Incorrect % | Failure % | Thesis (C/I/F %) | ms/image |\n";
  std::cout << "|---|---|---|---|---|---|---|\n";
  const auto& thesis = o.method == "epipolar" ? kThesisEpipolar : kThesisHistogram;
  for (const auto& r : results) {
    const auto it = thesis.find(r.detector + "+" + r.descriptor);
    const std::string th = ds.name == "stromovka" && it != thesis.end()
                               ? fmt(it->second.correct) + " / " + fmt(it->second.incorrect) + " / " +
                                     fmt(it->second.failure)
                               : "-";
    std::cout << "| " << r.detector << " | " << r.descriptor << " | " << fmt(r.total.pct(r.total.correct)) << " | "
              << fmt(r.total.pct(r.total.incorrect)) << " | " << fmt(r.total.pct(r.total.failure)) << " | " << th
              << " | " << fmt(r.ms_per_image) << " |\n";
  }
  if (results.size() == 1 && ds.locations.size() > 1) {
    std::cout << "\n| Location | Correct % | Incorrect % | Failure % |\n|---|---|---|---|\n";
    for (std::size_t l = 0; l < ds.locations.size(); ++l) {
      const Tally& t = results[0].per_location[l];
      std::cout << "| " << ds.locations[l] << " | " << fmt(t.pct(t.correct)) << " | " << fmt(t.pct(t.incorrect))
                << " | " << fmt(t.pct(t.failure)) << " |\n";
    }
  }
  if (results.size() == 1 && results[0].threshold) {
    const ThresholdTally& t = *results[0].threshold;
    std::cout << "\nConfidence threshold " << t.threshold << " (accepted: confidence >= threshold; "
              << results[0].threshold_origin << ")\n\n";
    std::cout << "| Side | Comparisons | Correct % | Incorrect % | No mode % |\n|---|---|---|---|---|\n";
    for (const auto& [name, side] : {std::pair<const char*, const ThresholdSide*>{"accepted", &t.accepted},
                                     std::pair<const char*, const ThresholdSide*>{"rejected", &t.rejected}}) {
      std::cout << "| " << name << " | " << side->comparisons << " | " << fmt(side->pct(side->correct)) << " | "
                << fmt(side->pct(side->incorrect)) << " | " << fmt(side->pct(side->no_mode)) << " |\n";
    }
    std::cout << "\nCorrect estimates accepted: " << t.accepted.correct << " of " << t.correct() << " ("
              << fmt(pct_of(t.accepted.correct, t.correct())) << " %); wrong or no estimate rejected: "
              << t.rejected.incorrect + t.rejected.no_mode << " of " << t.wrong() << " ("
              << fmt(pct_of(t.rejected.incorrect + t.rejected.no_mode, t.wrong())) << " %)\n";
  }
  if (results.size() == 1 && !results[0].by_features.empty()) {
    std::cout << "\n| Features | Correct % |\n|---|---|\n";
    for (const auto& [n, p] : results[0].by_features) std::cout << "| " << n << " | " << fmt(p) << " |\n";
  }
}

}  // namespace exabot::feature_eval
