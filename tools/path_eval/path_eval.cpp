// exabot_path_eval: runs the path detector on every image of a folder; with masks, scores
// the detected path region against the given mask classes (IoU, precision, recall).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common.hpp"
#include "exabot/path_follower/path_detector.hpp"

namespace fs = std::filesystem;
using namespace exabot::path_follower;

namespace {

const char* kHelp =
    "Usage: exabot_path_eval --images DIR [--masks DIR --path-classes 3[,4]] [--out DIR]\n"
    "                        [--json FILE] [--process-width PX] [--set key=value]...\n"
    "Runs the segmentation-based path detector (thesis Ch. 4) on every image in DIR.\n"
    "  --images DIR        input frames (png/jpg/bmp/ppm)\n"
    "  --masks DIR         label masks with the same file names (8-bit class index per pixel)\n"
    "  --path-classes L    comma-separated mask classes that count as path (default 3)\n"
    "  --out DIR           write <name>_mask.png (255 = path) and <name>_overlay.png\n"
    "  --json FILE         write mean_iou, mean_precision, mean_recall, per_image (atomically)\n"
    "  --process-width PX  resize frames to this width before detection, 0 = native (default 320,\n"
    "                      the thesis resolution); masks are scored at the original size\n"
    "  --set key=value     override a detector parameter; keys:\n";

struct Options {
  fs::path images, masks, out, json;
  std::vector<int> path_classes{3};
  int process_width = 320;
  std::vector<std::string> overrides;
};

Options parse(int argc, char** argv) {
  Options o;
  bool classes_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw tools::UsageError(a + ": missing value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kHelp << tools::override_keys();
      std::exit(0);
    } else if (a == "--images") {
      o.images = value();
    } else if (a == "--masks") {
      o.masks = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--path-classes") {
      o.path_classes.clear();
      classes_given = true;
      std::stringstream ss(value());
      std::string item;
      while (std::getline(ss, item, ',')) {
        try {
          const int c = std::stoi(item);
          if (c < 0 || c > 255) throw std::out_of_range("class");
          o.path_classes.push_back(c);
        } catch (const std::exception&) {
          throw tools::UsageError("--path-classes: '" + item + "' is not a class index 0..255");
        }
      }
      if (o.path_classes.empty()) throw tools::UsageError("--path-classes: empty list");
    } else if (a == "--process-width") {
      const std::string v = value();
      try {
        o.process_width = std::stoi(v);
      } catch (const std::exception&) {
        throw tools::UsageError("--process-width: '" + v + "' is not an integer");
      }
      if (o.process_width != 0 && o.process_width < 32) {
        throw tools::UsageError("--process-width: must be 0 or at least 32 px");
      }
    } else if (a == "--set") {
      o.overrides.push_back(value());
    } else {
      throw tools::UsageError("unknown argument '" + a + "' (see --help)");
    }
  }
  if (o.images.empty()) throw tools::UsageError("--images DIR is required");
  if (classes_given && o.masks.empty()) throw tools::UsageError("--path-classes needs --masks");
  return o;
}

struct Score {
  std::string file;
  double iou = 0.0, precision = 0.0, recall = 0.0;
  bool found = false;
};

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  PathFollowerConfig config;
  try {
    opt = parse(argc, argv);
    for (const std::string& s : opt.overrides) tools::apply_override(config, s);
    config.validate();
  } catch (const std::exception& e) {
    std::cerr << "exabot_path_eval: " << e.what() << "\n";
    return 2;
  }
  std::vector<fs::path> files;
  try {
    files = tools::list_images(opt.images);
    if (!opt.masks.empty() && !fs::is_directory(opt.masks)) {
      throw tools::UsageError("--masks: '" + opt.masks.string() + "' is not a directory");
    }
    if (!opt.out.empty()) fs::create_directories(opt.out);
  } catch (const std::exception& e) {
    std::cerr << "exabot_path_eval: " << e.what() << "\n";
    return 2;
  }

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
      cv::imwrite((opt.out / (stem + "_mask.png")).string(), mask);
      cv::imwrite((opt.out / (stem + "_overlay.png")).string(), draw_debug(frame, result));
    }
    if (!scoring) continue;
    const fs::path mask_file = opt.masks / file.filename();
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
    std::ostringstream js;
    js.precision(6);
    js << "{\n  \"images\": " << files.size() << ",\n  \"found\": " << found << ",\n  \"failed\": " << failed;
    if (scoring) {
      js << ",\n  \"mean_iou\": " << mi << ",\n  \"mean_precision\": " << mp << ",\n  \"mean_recall\": " << mr
         << ",\n  \"per_image\": [";
      for (std::size_t i = 0; i < scores.size(); ++i) {
        const Score& s = scores[i];
        js << (i ? ",\n" : "\n") << "    {\"file\": \"" << s.file << "\", \"iou\": " << s.iou
           << ", \"precision\": " << s.precision << ", \"recall\": " << s.recall << "}";
      }
      js << "\n  ]";
    }
    js << "\n}\n";
    try {
      tools::write_file_atomically(opt.json, js.str());
    } catch (const std::exception& e) {
      std::cerr << "exabot_path_eval: --json: " << e.what() << "\n";
      return 1;
    }
  }
  return failed == 0 ? 0 : 1;
}
