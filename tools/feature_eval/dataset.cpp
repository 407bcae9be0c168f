#include "dataset.hpp"

#include "exabot/features/frame_pipeline.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace exabot::feature_eval {
namespace fs = std::filesystem;

namespace {
cv::Mat read_gray(const std::string& path) {
  cv::Mat g = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (g.empty()) throw DatasetError("image '" + path + "': cannot be read as an image");
  return g;
}
}  // namespace

Dataset load_grid_dataset(const std::string& dir) {
  Dataset ds;
  ds.name = fs::path(dir).filename().string();
  const fs::path images = fs::path(dir) / "images";
  if (!fs::is_directory(images)) throw DatasetError("dataset '" + dir + "': no images/ folder");
  std::map<int, std::map<int, std::string>> by_location;  // location -> month -> path
  for (const auto& entry : fs::directory_iterator(images)) {
    const std::string stem = entry.path().stem().string();
    if (stem.size() != 4 || !std::all_of(stem.begin(), stem.end(), ::isdigit)) continue;
    by_location[std::stoi(stem.substr(2, 2))][std::stoi(stem.substr(0, 2))] = entry.path().string();
  }
  if (by_location.empty()) throw DatasetError("dataset '" + dir + "': no images/MMLL.* files");
  for (const auto& [location, months] : by_location) {
    const std::string gt = (fs::path(dir) / "ground_truth" / ("location_" + std::to_string(location) + ".txt")).string();
    std::ifstream in(gt);
    if (!in) throw DatasetError("ground truth '" + gt + "': cannot open");
    const int n = static_cast<int>(months.size());
    std::vector<float> m;
    float v;
    while (in >> v) m.push_back(v);
    if (static_cast<int>(m.size()) < n * n) {
      throw DatasetError("ground truth '" + gt + "': " + std::to_string(m.size()) + " numbers, need " +
                         std::to_string(n * n) + " (a " + std::to_string(n) + "x" + std::to_string(n) + " matrix)");
    }
    const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(m.size()))));
    const int loc_index = static_cast<int>(ds.locations.size());
    ds.locations.push_back("location " + std::to_string(location));
    std::vector<int> image_index, month_index;
    int mi = 0;
    for (const auto& [month, path] : months) {
      (void)month;
      image_index.push_back(static_cast<int>(ds.images.size()));
      month_index.push_back(mi++);
      ds.images.push_back({path, loc_index, read_gray(path)});
    }
    // Months are taken in file order; the matrix is indexed by month - 1 when it is 12x12.
    std::vector<int> row;
    for (const auto& [month, path] : months) {
      (void)path;
      row.push_back(side >= 12 ? month - 1 : static_cast<int>(row.size()));
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        ds.comparisons.push_back({image_index[i], image_index[j], loc_index, m[row[i] * side + row[j]]});
      }
    }
  }
  return ds;
}

Dataset load_pairs_dataset(const std::string& dir) {
  Dataset ds;
  ds.name = fs::path(dir).filename().string();
  ds.locations.push_back(ds.name);
  const fs::path a = fs::path(dir) / "season_00", b = fs::path(dir) / "season_01";
  if (!fs::is_directory(a) || !fs::is_directory(b)) throw DatasetError("dataset '" + dir + "': needs season_00/ and season_01/");
  auto list = [](const fs::path& p) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(p)) {
      const auto ext = e.path().extension().string();
      if (ext == ".jpg" || ext == ".png" || ext == ".ppm" || ext == ".bmp") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    return files;
  };
  const auto fa = list(a), fb = list(b);
  const std::string disp = (b / "displacements.txt").string();
  std::ifstream in(disp);
  if (!in) throw DatasetError("displacements '" + disp + "': cannot open");
  std::vector<float> dx;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    float x, y;
    if (ls >> x >> y) dx.push_back(x);
  }
  const std::size_t n = std::min({fa.size(), fb.size(), dx.size()});
  if (n == 0) throw DatasetError("dataset '" + dir + "': no frame pairs with displacements");
  for (std::size_t i = 0; i < n; ++i) {
    const int q = static_cast<int>(ds.images.size());
    ds.images.push_back({fa[i], 0, read_gray(fa[i])});
    ds.images.push_back({fb[i], 0, read_gray(fb[i])});
    ds.comparisons.push_back({q, q + 1, 0, dx[i]});
  }
  return ds;
}

int FeatureSet::prefix_rows(int n) const {
  if (n <= 0 || kps.empty()) return descriptors.rows;
  // Rows keep detection order, so the n strongest detections are the rows whose response is at
  // least that of the n-th strongest detection still present.
  std::vector<float> r;
  r.reserve(kps.size());
  for (const auto& k : kps) r.push_back(k.response);
  if (static_cast<int>(r.size()) <= n) return descriptors.rows;
  std::vector<float> sorted = r;
  std::nth_element(sorted.begin(), sorted.begin() + (n - 1), sorted.end(), std::greater<float>());
  const float cut = sorted[n - 1];
  int rows = 0;
  while (rows < descriptors.rows && r[rows] >= cut) ++rows;
  return std::min(rows, n);
}

ComparisonResult score_comparison(const FeatureSet& q, const FeatureSet& t, int norm, float truth_dx_px,
                                  int n_features, const cv::Size& image_size, const ScoreOptions& options) {
  ComparisonResult result;
  const int nq = q.prefix_rows(n_features), nt = t.prefix_rows(n_features);
  if (nq == 0 || nt == 0) return result;
  const cv::Mat qd = q.descriptors.rowRange(0, nq), td = t.descriptors.rowRange(0, nt);
  std::vector<cv::KeyPoint> qk(q.kps.begin(), q.kps.begin() + nq), tk(t.kps.begin(), t.kps.begin() + nt);
  const auto matches = features::match_ratio(qd, td, norm, options.ratio, options.match, &qk, &tk);
  bool ok = false;
  float estimate = 0.0f;
  if (options.method == "epipolar") {
    std::vector<cv::Point2f> p1, p2;
    for (const auto& m : matches) {
      p1.push_back(qk[m.queryIdx].pt);
      p2.push_back(tk[m.trainIdx].pt);
    }
    const auto r = features::epipolar_heading(p1, p2, image_size, options.epipolar);
    ok = r.ok;
    estimate = static_cast<float>(r.displacement_px);
  } else {
    std::vector<float> dx;
    dx.reserve(matches.size());
    for (const auto& m : matches) dx.push_back(tk[m.trainIdx].pt.x - qk[m.queryIdx].pt.x);
    const auto r = features::histogram_vote(dx, options.bin_width_px, options.e);
    ok = r.ok;
    estimate = r.displacement_px;
    if (r.h_max > 0) {
      result.margin = r.h_max - r.h_sec;
      result.error_px = std::fabs(estimate - truth_dx_px);
    }
  }
  result.estimate_px = estimate;
  if (!ok) {
    result.outcome = Outcome::kFailure;
  } else {
    result.outcome = std::fabs(estimate - truth_dx_px) <= options.tolerance_px ? Outcome::kCorrect : Outcome::kIncorrect;
  }
  return result;
}

int calibrate_e(const std::vector<ComparisonResult>& results, float tolerance_px, double max_incorrect_fraction) {
  const double allowed = max_incorrect_fraction * static_cast<double>(results.size());
  for (int e = 0; e < 100000; ++e) {
    int incorrect = 0;
    for (const auto& r : results) incorrect += r.margin > e && r.error_px > tolerance_px;
    if (incorrect <= allowed) return e;
  }
  return 100000;
}

void parallel_for(int n, int threads, const std::function<void(int)>& fn) {
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) fn(i);
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::max(1, threads); ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
}


Dataset with_clahe(const Dataset& raw, double clahe, int tiles) {
  Dataset ds = raw;
  if (clahe > 0.0) {
    for (auto& im : ds.images) {
      cv::Mat o;
      features::apply_clahe(im.gray, o, clahe, tiles);  // the frame pipeline's CLAHE
      im.gray = o;
    }
  }
  return ds;
}

}  // namespace exabot::feature_eval
