// exabot_sim_crop_texture: cuts a texture for the simulated worlds out of a real photograph.
// Used once per texture to make params/worlds/textures/*.jpg (the commands are listed in
// params/worlds/textures/SOURCES.md, so every texture can be remade from /work/shared/data).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <iostream>
#include <string>
#include <vector>

#include "exabot/cli/cli.hpp"

namespace {

// Makes a texture tile seamlessly: blends each border band with the opposite one, so the
// left column continues the right one and the top row continues the bottom one.
cv::Mat make_seamless(const cv::Mat& in) {
  cv::Mat f;
  in.convertTo(f, CV_32FC3);
  cv::Mat out = f.clone();
  const int band_x = f.cols / 4;
  const int band_y = f.rows / 4;
  for (int x = 0; x < band_x; ++x) {
    const float w = 0.5f * (1.0f - static_cast<float>(x) / static_cast<float>(band_x));
    const int mirror = f.cols - 1 - x;
    for (int y = 0; y < f.rows; ++y) {
      const cv::Vec3f a = f.at<cv::Vec3f>(y, x);
      const cv::Vec3f b = f.at<cv::Vec3f>(y, mirror);
      out.at<cv::Vec3f>(y, x) = a * (1.0f - w) + b * w;
      out.at<cv::Vec3f>(y, mirror) = b * (1.0f - w) + a * w;
    }
  }
  cv::Mat out2 = out.clone();
  for (int y = 0; y < band_y; ++y) {
    const float w = 0.5f * (1.0f - static_cast<float>(y) / static_cast<float>(band_y));
    const int mirror = f.rows - 1 - y;
    for (int x = 0; x < f.cols; ++x) {
      const cv::Vec3f a = out.at<cv::Vec3f>(y, x);
      const cv::Vec3f b = out.at<cv::Vec3f>(mirror, x);
      out2.at<cv::Vec3f>(y, x) = a * (1.0f - w) + b * w;
      out2.at<cv::Vec3f>(mirror, x) = b * (1.0f - w) + a * w;
    }
  }
  cv::Mat result;
  out2.convertTo(result, CV_8UC3);
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = exabot::cli;
  cli::App app("exabot_sim_crop_texture", "Cuts a texture for the simulated worlds out of a real photograph.");
  std::string image_path, out_path, rect_text, size_text;
  int quality = 85;
  bool seamless = false;
  auto& r = app.root();
  r.add_option("--image", image_path, "source photograph (any format OpenCV reads)")->type_name("FILE")->required();
  r.add_option("--rect", rect_text, "crop rectangle in source pixels")->type_name("X,Y,W,H")->required();
  r.add_option("--out", out_path, "the texture (JPEG)")->type_name("FILE.jpg")->required();
  r.add_option("--size", size_text, "resize the crop to WxH pixels (default: keep)")->type_name("WxH");
  cli::add_number(r, "--quality", quality, "Q", "JPEG quality 1..100 (default 85)")->check(cli::in_range(1, 100));
  r.add_flag("--mirror-tile", seamless,
             "blend the crop's borders so that it tiles without seams (for ground textures repeated over the plane)");
  app.footer("Exit status: 0 ok, 1 failed (reading or writing an image), 2 bad usage (also a --rect outside the image).");
  return app.run(argc, argv, [&]() -> int {
    const auto rv = cli::parse_number_list<int>("--rect", rect_text, ',', 4, "X,Y,W,H");
    if (rv[2] <= 0 || rv[3] <= 0) throw cli::UsageError("--rect: '" + rect_text + "' is not X,Y,W,H with W,H > 0");
    cv::Size size;
    if (!size_text.empty()) {
      const auto wh = cli::parse_number_list<int>("--size", size_text, 'x', 2, "WxH");
      if (wh[0] <= 0 || wh[1] <= 0) throw cli::UsageError("--size: '" + size_text + "' is not WxH with W,H > 0");
      size = cv::Size(wh[0], wh[1]);
    }
    const cv::Mat image = cv::imread(image_path, cv::IMREAD_COLOR);
    if (image.empty()) return app.failure("cannot read image '" + image_path + "'");
    const cv::Rect rect(rv[0], rv[1], rv[2], rv[3]);
    if ((rect & cv::Rect(0, 0, image.cols, image.rows)) != rect) {
      throw cli::UsageError("--rect lies outside the " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                            " image '" + image_path + "'");
    }
    cv::Mat crop = image(rect).clone();
    if (size.width > 0) cv::resize(crop, crop, size, 0, 0, cv::INTER_AREA);
    if (seamless) crop = make_seamless(crop);
    if (!cv::imwrite(out_path, crop, {cv::IMWRITE_JPEG_QUALITY, quality})) {
      return app.failure("cannot write '" + out_path + "'");
    }
    std::cout << out_path << " " << crop.cols << "x" << crop.rows << "\n";
    return cli::kExitOk;
  });
}
