// exabot_path_eval: runs the path detector on every image of a folder; with masks, scores
// the detected path region against the given mask classes (IoU, precision, recall).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common.hpp"
#include "exabot/cli/cli.hpp"
#include "exabot/path_follower/path_detector.hpp"

namespace fs = std::filesystem;
using namespace exabot::path_follower;
namespace cli = exabot::cli;

namespace {

struct Options {
  std::string images, masks, out, json, path_classes_text;
  std::vector<int> path_classes{3};
  int process_width = 320;
  std::vector<std::string> overrides;  // --set KEY=VALUE, handed to tools::apply_override in order
  bool describe = false;
};

void add_flags(cli::App& app, Options& o) {
  auto& r = app.root();
  r.add_option("--images", o.images, "input frames (png/jpg/bmp/ppm)")->type_name("DIR");
  r.add_option("--masks", o.masks, "label masks with the same file names (8-bit class index per pixel)")
      ->type_name("DIR");
  r.add_option("--path-classes", o.path_classes_text, "comma-separated mask classes that count as path (default 3)")
      ->type_name("L");
  r.add_option("--out", o.out, "write <name>_mask.png (255 = path) and <name>_overlay.png")->type_name("DIR");
  cli::add_json_flag(r, o.json, "write mean_iou, mean_precision, mean_recall, per_image (atomically)");
  cli::add_number(r, "--process-width", o.process_width, "PX",
                  "resize frames to this width before detection, 0 = native (default 320, the thesis resolution); "
                  "masks are scored at the original size");
  cli::add_describe_flag(r, o.describe,
                         "print every detector parameter (after --set) with its default, range, unit and "
                         "description, then exit");
  cli::add_set_flag(r, o.overrides,
                    "override a detector parameter (the path_follower component's parameter of the same key; keys "
                    "below)");
  app.footer("--set keys:\n" + tools::override_keys() +
             "Exit status: 0 ok, 1 an image or mask could not be read or scored (or --json not written), 2 bad usage "
             "(flags, --set, the --images/--masks folders).");
}

// Checks what the flags' own checks cannot: combinations, the class list, the width.
void check(Options& o) {
  if (o.images.empty() && !o.describe) throw cli::UsageError("--images DIR is required");
  if (!o.path_classes_text.empty()) {
    if (o.masks.empty()) throw cli::UsageError("--path-classes needs --masks");
    o.path_classes.clear();
    std::size_t start = 0;
    while (true) {
      const std::size_t end = o.path_classes_text.find(',', start);
      const std::string item = o.path_classes_text.substr(start, end == std::string::npos ? end : end - start);
      const auto c = cli::parse_number<int>(item);
      if (!c || *c < 0 || *c > 255) throw cli::UsageError("--path-classes: '" + item + "' is not a class index 0..255");
      o.path_classes.push_back(*c);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  if (o.process_width != 0 && o.process_width < 32) {
    throw cli::UsageError("--process-width: must be 0 or at least 32 px");
  }
}

struct Score {
  std::string file;
  double iou = 0.0, precision = 0.0, recall = 0.0;
  bool found = false;
};

int evaluate(const cli::App& app, Options& opt) {
  check(opt);
  PathFollowerConfig config;
  for (const std::string& assignment : opt.overrides) tools::apply_override(config, assignment);
  try {
    config.validate();
  } catch (const std::exception& e) {
    throw cli::UsageError(e.what());
  }
  if (opt.describe) {
    std::cout << tools::describe_parameters(config);
    return cli::kExitOk;
  }
  const std::vector<fs::path> files = tools::list_images(opt.images);
  if (!opt.masks.empty() && !fs::is_directory(opt.masks)) {
    throw cli::UsageError("--masks: '" + opt.masks + "' is not a directory");
  }
  if (!opt.out.empty()) fs::create_directories(opt.out);

  PathDetector detector(config);
  PathResult result;
  std::vector<Score> scores;
  int found = 0, failed = 0;
  const bool scoring = !opt.masks.empty();
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path& file = files[i];
    std::cerr << "[" << (i + 1) << "/" << files.size() << "] " << file.filename().string() << "\n";
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      std::cerr << "exabot_path_eval: cannot read image '" << file.string() << "', skipped\n";
      ++failed;
      continue;
    }
    cv::Mat frame = image;
    if (opt.process_width > 0 && image.cols != opt.process_width) {
      const int h = static_cast<int>(std::lround(image.rows * double(opt.process_width) / image.cols));
      cv::resize(image, frame, cv::Size(opt.process_width, h), 0, 0, cv::INTER_AREA);
    }
    detector.process(frame, result);
    if (result.status == PathStatus::kBadInput) {
      std::cerr << "exabot_path_eval: '" << file.string() << "': " << result.message << ", skipped\n";
      ++failed;
      continue;
    }
    found += result.found ? 1 : 0;
    std::cerr << "    " << to_string(result.status) << ", horizon row " << result.horizon_row << ", "
              << result.segment_count << " segments, " << result.mixture_elements << " ROI elements ("
              << result.kept_elements << " kept), confidence " << result.confidence << ", "
              << result.total_ms << " ms" << (result.message.empty() ? "" : ", ") << result.message << "\n";
    cv::Mat mask;
    cv::resize(result.path_mask, mask, image.size(), 0, 0, cv::INTER_NEAREST);
    if (!opt.out.empty()) {
      const std::string stem = file.stem().string();
      cv::imwrite((fs::path(opt.out) / (stem + "_mask.png")).string(), mask);
      cv::imwrite((fs::path(opt.out) / (stem + "_overlay.png")).string(), draw_debug(frame, result));
    }
    if (!scoring) continue;
    const fs::path mask_file = fs::path(opt.masks) / file.filename();
    const cv::Mat labels = cv::imread(mask_file.string(), cv::IMREAD_UNCHANGED);
    if (labels.empty() || labels.type() != CV_8UC1 || labels.size() != image.size()) {
      std::cerr << "exabot_path_eval: mask '" << mask_file.string()
                << "' missing, not 8-bit single channel, or not the image size; image not scored\n";
      ++failed;
      continue;
    }
    cv::Mat truth = cv::Mat::zeros(labels.size(), CV_8UC1);
    for (const int c : opt.path_classes) truth.setTo(255, labels == c);
    const double tp = cv::countNonZero(truth & mask);
    const double pred = cv::countNonZero(mask), gt = cv::countNonZero(truth);
    Score s;
    s.file = file.filename().string();
    s.found = result.found;
    const double uni = pred + gt - tp;
    s.iou = uni > 0 ? tp / uni : 1.0;
    s.precision = pred > 0 ? tp / pred : (gt > 0 ? 0.0 : 1.0);
    s.recall = gt > 0 ? tp / gt : 1.0;
    scores.push_back(s);
  }

  double mi = 0, mp = 0, mr = 0;
  for (const Score& s : scores) {
    mi += s.iou;
    mp += s.precision;
    mr += s.recall;
  }
  if (!scores.empty()) {
    mi /= scores.size();
    mp /= scores.size();
    mr /= scores.size();
  }
  if (scoring) {
    std::printf("%-32s %7s %9s %7s %5s\n", "file", "iou", "precision", "recall", "found");
    for (const Score& s : scores) {
      std::printf("%-32s %7.3f %9.3f %7.3f %5s\n", s.file.c_str(), s.iou, s.precision, s.recall,
                  s.found ? "yes" : "no");
    }
    std::printf("%-32s %7.3f %9.3f %7.3f %5d/%zu\n", "mean", mi, mp, mr, found, files.size());
  } else {
    std::printf("path found on %d of %zu images\n", found, files.size());
  }
  if (!opt.json.empty()) {
    cli::OrderedJson js;
    js["images"] = files.size();
    js["found"] = found;
    js["failed"] = failed;
    if (scoring) {
      js["mean_iou"] = mi;
      js["mean_precision"] = mp;
      js["mean_recall"] = mr;
      js["per_image"] = cli::OrderedJson::array();
      for (const Score& sc : scores) {
        js["per_image"].push_back(
            {{"file", sc.file}, {"iou", sc.iou}, {"precision", sc.precision}, {"recall", sc.recall}});
      }
    }
    try {
      cli::write_json(opt.json, js);
    } catch (const std::exception& e) {
      return app.failure(std::string("--json: ") + e.what());
    }
  }
  return failed == 0 ? cli::kExitOk : cli::kExitFailed;
}

}  // namespace

int main(int argc, char** argv) {
  cli::App app("exabot_path_eval",
               "Runs the segmentation-based path detector (thesis Ch. 4) on every image in DIR; with masks, scores the\n"
               "detected path region against the given mask classes (IoU, precision, recall).");
  Options opt;
  add_flags(app, opt);
  return app.run(argc, argv, [&] { return evaluate(app, opt); });
}
