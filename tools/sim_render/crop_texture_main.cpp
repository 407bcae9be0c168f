// exabot_sim_crop_texture: cuts a texture for the simulated worlds out of a real photograph.
// Used once per texture to make params/worlds/textures/*.jpg (the commands are listed in
// params/worlds/textures/SOURCES.md, so every texture can be remade from /work/shared/data).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace {

void print_help() {
  std::cout << "Usage: exabot_sim_crop_texture --image FILE --rect X,Y,W,H --out FILE.jpg\n"
               "                               [--size WxH] [--quality Q] [--mirror-tile]\n"
               "  --image FILE    source photograph (any format OpenCV reads)\n"
               "  --rect X,Y,W,H  crop rectangle in source pixels\n"
               "  --size WxH      resize the crop to WxH pixels (default: keep)\n"
               "  --quality Q     JPEG quality 1..100 (default 85)\n"
               "  --mirror-tile   blend the crop's borders so that it tiles without seams\n"
               "                  (for ground textures repeated over the plane)\n";
}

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
  std::string image_path;
  std::string out_path;
  int rx = -1, ry = -1, rw = -1, rh = -1;
  int sw = 0, sh = 0;
  int quality = 85;
  bool seamless = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "exabot_sim_crop_texture: " << name << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      print_help();
      return 0;
    } else if (arg == "--image") {
      image_path = value("--image");
    } else if (arg == "--out") {
      out_path = value("--out");
    } else if (arg == "--rect") {
      const std::string v = value("--rect");
      if (std::sscanf(v.c_str(), "%d,%d,%d,%d", &rx, &ry, &rw, &rh) != 4 || rw <= 0 || rh <= 0) {
        std::cerr << "exabot_sim_crop_texture: --rect '" << v << "' is not X,Y,W,H with W,H > 0\n";
        return 2;
      }
    } else if (arg == "--size") {
      const std::string v = value("--size");
      if (std::sscanf(v.c_str(), "%dx%d", &sw, &sh) != 2 || sw <= 0 || sh <= 0) {
        std::cerr << "exabot_sim_crop_texture: --size '" << v << "' is not WxH with W,H > 0\n";
        return 2;
      }
    } else if (arg == "--quality") {
      quality = std::stoi(value("--quality"));
      if (quality < 1 || quality > 100) {
        std::cerr << "exabot_sim_crop_texture: --quality must be 1..100\n";
        return 2;
      }
    } else if (arg == "--mirror-tile") {
      seamless = true;
    } else {
      std::cerr << "exabot_sim_crop_texture: unknown argument '" << arg << "' (see --help)\n";
      return 2;
    }
  }
  if (image_path.empty() || out_path.empty() || rw <= 0) {
    std::cerr << "exabot_sim_crop_texture: --image, --rect and --out are required (see --help)\n";
    return 2;
  }
  const cv::Mat image = cv::imread(image_path, cv::IMREAD_COLOR);
  if (image.empty()) {
    std::cerr << "exabot_sim_crop_texture: cannot read image '" << image_path << "'\n";
    return 1;
  }
  const cv::Rect rect(rx, ry, rw, rh);
  if ((rect & cv::Rect(0, 0, image.cols, image.rows)) != rect) {
    std::cerr << "exabot_sim_crop_texture: --rect lies outside the " << image.cols << "x"
              << image.rows << " image '" << image_path << "'\n";
    return 2;
  }
  cv::Mat crop = image(rect).clone();
  if (sw > 0) {
    cv::resize(crop, crop, cv::Size(sw, sh), 0, 0, cv::INTER_AREA);
  }
  if (seamless) {
    crop = make_seamless(crop);
  }
  if (!cv::imwrite(out_path, crop, {cv::IMWRITE_JPEG_QUALITY, quality})) {
    std::cerr << "exabot_sim_crop_texture: cannot write '" << out_path << "'\n";
    return 1;
  }
  std::cout << out_path << " " << crop.cols << "x" << crop.rows << "\n";
  return 0;
}
