// The screenshot of a run report (report_browser_check.mjs) read back with OpenCV: a PNG of the
// viewport that is not blank (varied grey levels, a good share of non-white pixels, some colour:
// the plots' lines and the frames).
// usage: report_png_check FILE.png  (exit 0 ok, 1 blank or unreadable)
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: report_png_check FILE.png\n");
    return 2;
  }
  const cv::Mat img = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (img.empty()) {
    std::fprintf(stderr, "report_png_check: cannot read '%s'\n", argv[1]);
    return 1;
  }
  cv::Mat grey, hsv;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  const double non_white = static_cast<double>(cv::countNonZero(grey < 240)) / static_cast<double>(grey.total());
  std::vector<cv::Mat> ch;
  cv::split(hsv, ch);
  const double coloured = static_cast<double>(cv::countNonZero(ch[1] > 80)) / static_cast<double>(grey.total());
  const bool ok = stddev[0] > 10.0 && non_white > 0.02 && coloured > 0.0005;
  std::printf("{\"width\": %d, \"height\": %d, \"grey_stddev\": %.2f, \"non_white\": %.4f, \"coloured\": %.4f, \"ok\": %s}\n",
              img.cols, img.rows, stddev[0], non_white, coloured, ok ? "true" : "false");
  return ok ? 0 : 1;
}
