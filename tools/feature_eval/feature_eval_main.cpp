// exabot_feature_eval: the feature evaluation of thesis Ch. 6 (Tables 6.1/6.2, Fig. 6.18) and the
// voting protocols. Results (Markdown table) on stdout, progress on stderr, --json FILE written
// atomically. The parts: options.* (flags), folds.* (leave-one-location-out), thesis.cpp,
// vote.cpp, vote_cv.cpp, vote_grid.* (protocols), report.* (table and JSON).
#include <iostream>
#include <string>

#include "exabot/cli/cli.hpp"
#include "options.hpp"
#include "protocols.hpp"
#include "report.hpp"

namespace {

namespace cli = exabot::cli;
using namespace exabot::feature_eval;

int run(Options& o) {
  resolve(o);
  if (o.describe) {
    std::cout << exabot::config::describe_text(exabot::teach_replay::replay_table().describe(o.vote));
    return 0;
  }
  check(o);
  const Dataset ds = with_clahe(o.dataset.empty() ? load_pairs_dataset(o.pairs_dataset) : load_grid_dataset(o.dataset),
                                o.clahe, o.clahe_tiles);
  std::vector<RunResult> results;
  if (o.cross_validate && o.method == "vote") {
    results.push_back(run_vote_cross_validation(ds, o));
  } else if (o.method == "vote") {
    results.push_back(run_vote(ds, o));
  } else if (o.cross_validate) {
    results.push_back(run_grief_cross_validation(ds, o));
  } else if (o.all) {
    results = run_thesis_all(ds, o);
  } else {
    results.push_back(run_thesis(ds, o, o.detector, o.extractor, !o.no_sweep));
  }
  print_table(ds, results, o);
  if (!o.json.empty()) {
    cli::write_json(o.json, results_json(ds, results, o));
    std::cerr << "wrote " << o.json << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_feature_eval",
               "Scores heading estimation from matched features (thesis Ch. 6): --dataset DIR (all ordered month\n"
               "pairs per location) or --pairs-dataset DIR (frame i of season_00 against frame i of season_01).");
  Options o;
  for (int i = 0; i < argc; ++i) o.command_line += (i > 0 ? " " : "") + std::string(argv[i]);
  add_flags(app, o);
  return app.run(argc, argv, [&] { return run(o); });
}
