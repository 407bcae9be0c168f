// The optional CUDA Quick shift (exabot_path_follower_cuda) against the CPU oracle
// segment_quick_shift. Registered only when the CUDA library is built.
//
// Two levels:
//  - QuickShiftCudaDeviceCode: the kernels' per-cell functions (detail/quick_shift_device.hpp)
//    run in a host loop must give exactly the CPU labels. Runs everywhere the library builds,
//    GPU or not, so the kernel definitions are checked on CI machines without a GPU.
//  - QuickShiftCudaGpu: the real kernels; skipped (with the runtime's reason) when
//    cuda_device_available() is false. Agreement bound: the GPU's expf may differ from glibc's
//    by an ulp or two, which can flip a density comparison and move a link; we require that
//    >= 99% of the pixels lie in matched segments, both ways (segment purity, defined below).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/path_follower/quick_shift_cuda.hpp"
#include "exabot/path_follower/steps.hpp"

namespace exabot::path_follower {
namespace {

const std::string kShared = EXABOT_SHARED_DIR;
constexpr double kMinPurity = 0.99;

cv::Mat load_frame(const std::string& relative, cv::Size size = {320, 240}) {
  const cv::Mat img = cv::imread(kShared + "/data/" + relative);
  if (img.empty()) return img;
  cv::Mat small;
  cv::resize(img, small, size, 0, 0, cv::INTER_AREA);
  return small;
}

std::vector<std::string> real_frames() {
  std::vector<std::string> files;
  for (int i = 0; i < 9; ++i) files.push_back("trails/trail_" + std::to_string(i) + ".jpg");
  for (const char* name : {"0016E5_07959.png", "0016E5_08013.png", "0016E5_08091.png", "0016E5_08141.png"}) {
    files.push_back(std::string("camvid_val/images/") + name);
  }
  return files;
}

// Fraction of the pixels of `a` that lie in the segment of `b` overlapping their own `a`
// segment most (1 = every segment of `a` inside one segment of `b`). Label numbering does not
// matter, so a single extra segment early in the frame does not count as a frame-wide change.
double purity(const cv::Mat& a, const cv::Mat& b) {
  std::map<std::pair<int, int>, int> joint;
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) ++joint[{a.at<int>(y, x), b.at<int>(y, x)}];
  }
  std::map<int, int> best;
  for (const auto& [key, count] : joint) best[key.first] = std::max(best[key.first], count);
  long long matched = 0;
  for (const auto& [label, count] : best) matched += count;
  return double(matched) / double(a.total());
}

double partition_agreement(const cv::Mat& a, const cv::Mat& b) { return std::min(purity(a, b), purity(b, a)); }

// The device code path on the host: the same per-cell functions the kernels call, in a loop,
// then sequential pointer jumping and the library's label numbering.
int run_device_code_on_host(const cv::Mat& grid, const SegmentationConfig& config, cv::Mat& labels) {
  const auto p = detail::make_quick_shift_params(config, grid.cols, grid.rows);
  const int n = grid.cols * grid.rows;
  const auto* bgr = grid.ptr<std::uint8_t>();
  std::vector<float> density(n);
  std::vector<std::int32_t> parent(n);
  for (int y = 0; y < grid.rows; ++y)
    for (int x = 0; x < grid.cols; ++x) density[y * grid.cols + x] = detail::qs_density(bgr, p, x, y);
  for (int y = 0; y < grid.rows; ++y)
    for (int x = 0; x < grid.cols; ++x) parent[y * grid.cols + x] = detail::qs_parent(bgr, density.data(), p, x, y);
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      const std::int32_t next = detail::qs_jump(parent.data(), i);
      if (next != parent[i]) {
        parent[i] = next;
        changed = true;
      }
    }
  }
  labels.create(grid.size(), CV_32SC1);
  std::vector<std::int32_t> scratch;
  return detail::label_modes(parent.data(), scratch, labels);
}

SegmentationConfig quick_shift_config(int grid_step = 1) {
  SegmentationConfig config;
  config.method = SegmentationMethod::kQuickShift;
  config.graph_grid_step = grid_step;
  return config;
}

// ---- device code on the host (no GPU needed) ------------------------------------------

TEST(QuickShiftCudaDeviceCode, GivenRealFrames_WhenKernelCodeRunsOnHost_ThenLabelsEqualCpuOracleExactly) {
  // Three trails and one CamVid frame at 320x240 (the CPU costs ~80 ms per frame here).
  for (const std::string file : {"trails/trail_0.jpg", "trails/trail_3.jpg", "trails/trail_5.jpg",
                                 "camvid_val/images/0016E5_08091.png"}) {
    const cv::Mat frame = load_frame(file);
    ASSERT_FALSE(frame.empty()) << file;
    const auto config = quick_shift_config();
    cv::Mat cpu, emulated;
    const int cpu_count = segment_quick_shift(frame, config, cpu);
    const int emulated_count = run_device_code_on_host(frame, config, emulated);
    EXPECT_EQ(emulated_count, cpu_count) << file;
    EXPECT_EQ(cv::countNonZero(cpu != emulated), 0) << file;
    EXPECT_GT(cpu_count, 10) << file << ": a real frame has many segments";
  }
}

TEST(QuickShiftCudaDeviceCode, GivenOtherSigmaTauRatio_WhenKernelCodeRunsOnHost_ThenLabelsEqualCpuOracle) {
  const cv::Mat frame = load_frame("trails/trail_2.jpg", {160, 120});
  ASSERT_FALSE(frame.empty());
  for (const auto& [sigma, tau, ratio] : {std::tuple{1.0, 4.0, 0.5}, std::tuple{3.0, 10.0, 0.25},
                                          std::tuple{2.0, 8.0, 2.0}}) {
    auto config = quick_shift_config();
    config.quickshift_sigma = sigma;
    config.quickshift_tau = tau;
    config.quickshift_ratio = ratio;
    cv::Mat cpu, emulated;
    const int cpu_count = segment_quick_shift(frame, config, cpu);
    EXPECT_EQ(run_device_code_on_host(frame, config, emulated), cpu_count) << sigma << " " << tau << " " << ratio;
    EXPECT_EQ(cv::countNonZero(cpu != emulated), 0) << sigma << " " << tau << " " << ratio;
  }
}

// The agreement measure used for the GPU must tell different segmentations apart, or the GPU
// test below could not fail.
TEST(QuickShiftCudaDeviceCode, GivenDifferentTau_WhenPartitionsCompared_ThenAgreementIsBelowTheBound) {
  const cv::Mat frame = load_frame("trails/trail_4.jpg");
  ASSERT_FALSE(frame.empty());
  auto coarse = quick_shift_config();
  auto fine = quick_shift_config();
  fine.quickshift_tau = 6.0;
  cv::Mat a, b;
  segment_quick_shift(frame, coarse, a);
  segment_quick_shift(frame, fine, b);
  EXPECT_DOUBLE_EQ(partition_agreement(a, a), 1.0);
  EXPECT_LT(partition_agreement(a, b), kMinPurity);
}

// ---- error paths (no GPU needed: checked before any CUDA call) ---------------------------

TEST(QuickShiftCudaErrors, GivenNonBgrFrame_WhenSegmented_ThenFalseWithReasonAndNoThrow) {
  QuickShiftCuda segmenter;
  cv::Mat labels;
  std::string error;
  int count = -1;
  const cv::Mat grey(240, 320, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(segmenter.segment(grey, quick_shift_config(), labels, &count, &error));
  EXPECT_NE(error.find("CV_8UC3"), std::string::npos) << error;
  EXPECT_EQ(count, 0);
}

TEST(QuickShiftCudaErrors, GivenInvalidConfig_WhenSegmented_ThenFalseNamingTheField) {
  const cv::Mat frame = load_frame("trails/trail_1.jpg", {80, 60});
  ASSERT_FALSE(frame.empty());
  for (const auto& [field, value] : {std::pair{"quickshift_sigma", 0.0}, std::pair{"quickshift_tau", 31.0},
                                     std::pair{"quickshift_ratio", -1.0}}) {
    auto config = quick_shift_config();
    if (std::string(field) == "quickshift_sigma") config.quickshift_sigma = value;
    if (std::string(field) == "quickshift_tau") config.quickshift_tau = value;
    if (std::string(field) == "quickshift_ratio") config.quickshift_ratio = value;
    EXPECT_THROW(config.validate(), ConfigError) << field;  // the CPU-side contract
    cv::Mat labels;
    std::string error;
    EXPECT_FALSE(segment_quick_shift_cuda(frame, config, labels, nullptr, &error)) << field;
    EXPECT_NE(error.find(field), std::string::npos) << error;
  }
}

TEST(QuickShiftCudaErrors, GivenNoDevice_WhenSegmented_ThenFalseWithRuntimeReason) {
  std::string reason;
  if (cuda_device_available(&reason)) GTEST_SKIP() << "a CUDA device is present; this checks the no-device path";
  EXPECT_FALSE(reason.empty());
  const cv::Mat frame = load_frame("trails/trail_1.jpg", {80, 60});
  ASSERT_FALSE(frame.empty());
  cv::Mat labels;
  std::string error;
  EXPECT_FALSE(segment_quick_shift_cuda(frame, quick_shift_config(), labels, nullptr, &error));
  EXPECT_FALSE(error.empty());
}

// ---- the real kernels (GPU only) -------------------------------------------------------

class QuickShiftCudaGpu : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string reason;
    if (!cuda_device_available(&reason)) {
      GTEST_SKIP() << "no usable CUDA device (" << reason << "); run this test on a machine with a GPU";
    }
  }
};

TEST_F(QuickShiftCudaGpu, GivenRealFrames_WhenSegmentedOnGpu_ThenPartitionsAgreeWithCpu) {
  QuickShiftCuda segmenter;
  int exact_frames = 0;
  for (const std::string& file : real_frames()) {
    const cv::Mat frame = load_frame(file);
    ASSERT_FALSE(frame.empty()) << file;
    const auto config = quick_shift_config();
    cv::Mat cpu, gpu;
    const int cpu_count = segment_quick_shift(frame, config, cpu);
    int gpu_count = 0;
    std::string error;
    ASSERT_TRUE(segmenter.segment(frame, config, gpu, &gpu_count, &error)) << file << ": " << error;
    ASSERT_EQ(gpu.size(), frame.size());
    ASSERT_EQ(gpu.type(), CV_32SC1);
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(gpu, &lo, &hi);
    EXPECT_EQ(lo, 0.0) << file;
    EXPECT_EQ(hi, gpu_count - 1.0) << file;
    const double agreement = partition_agreement(cpu, gpu);
    EXPECT_GE(agreement, kMinPurity) << file << ": cpu " << cpu_count << " segments, gpu " << gpu_count;
    EXPECT_LE(std::abs(gpu_count - cpu_count), 2 + cpu_count / 50) << file;
    if (cv::countNonZero(cpu != gpu) == 0) ++exact_frames;
  }
  RecordProperty("frames_with_identical_labels", exact_frames);
}

TEST_F(QuickShiftCudaGpu, GivenGridStep2_WhenSegmentedOnGpu_ThenAgreesWithCpuAtFrameSize) {
  const cv::Mat frame = load_frame("camvid_val/images/0016E5_07959.png", {640, 480});
  ASSERT_FALSE(frame.empty());
  const auto config = quick_shift_config(2);
  cv::Mat cpu, gpu;
  segment_quick_shift(frame, config, cpu);
  std::string error;
  ASSERT_TRUE(segment_quick_shift_cuda(frame, config, gpu, nullptr, &error)) << error;
  ASSERT_EQ(gpu.size(), frame.size());
  EXPECT_GE(partition_agreement(cpu, gpu), kMinPurity);
}

TEST_F(QuickShiftCudaGpu, GivenChangingSizesAndRoiInput_WhenReused_ThenEachResultMatchesAFreshRun) {
  QuickShiftCuda reused;
  const cv::Mat big = load_frame("trails/trail_6.jpg", {640, 480});
  ASSERT_FALSE(big.empty());
  const cv::Mat roi = big(cv::Rect(100, 50, 320, 240));  // not continuous
  for (const cv::Mat& frame : {load_frame("trails/trail_6.jpg", {160, 120}), big, roi, cv::Mat(big, cv::Rect(0, 0, 33, 17))}) {
    const auto config = quick_shift_config();
    cv::Mat a, b;
    int count_a = 0, count_b = 0;
    std::string error;
    ASSERT_TRUE(reused.segment(frame, config, a, &count_a, &error)) << error;
    ASSERT_TRUE(segment_quick_shift_cuda(frame, config, b, &count_b, &error)) << error;
    EXPECT_EQ(count_a, count_b);
    EXPECT_EQ(cv::countNonZero(a != b), 0);  // the GPU is deterministic: no atomics decide links
  }
  cv::Mat empty_labels;
  int count = -1;
  EXPECT_TRUE(reused.segment(cv::Mat(0, 0, CV_8UC3), quick_shift_config(), empty_labels, &count));
  EXPECT_EQ(count, 0);
  EXPECT_TRUE(empty_labels.empty());
}

}  // namespace
}  // namespace exabot::path_follower
