#include "common.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <functional>
#include <map>
#include <sstream>

namespace exabot::path_follower::tools {

namespace {

double parse_double(const std::string& key, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument("trailing");
    return v;
  } catch (const std::exception&) {
    throw UsageError("--set " + key + ": '" + text + "' is not a number");
  }
}

std::array<double, 3> parse_triple(const std::string& key, const std::string& text) {
  std::array<double, 3> out{};
  std::stringstream ss(text);
  std::string item;
  int i = 0;
  while (std::getline(ss, item, ',')) {
    if (i >= 3) break;
    out[i++] = parse_double(key, item);
  }
  if (i != 3) throw UsageError("--set " + key + ": expected three comma-separated numbers (H,S,V)");
  return out;
}

bool parse_bool(const std::string& key, const std::string& text) {
  if (text == "1" || text == "true") return true;
  if (text == "0" || text == "false") return false;
  throw UsageError("--set " + key + ": '" + text + "' is not true/false");
}

using Setter = std::function<void(PathFollowerConfig&, const std::string&, const std::string&)>;

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = [] {
    std::map<std::string, Setter> t;
    auto num = [&t](const std::string& name, auto member) {
      t[name] = [member](PathFollowerConfig& c, const std::string& k, const std::string& v) {
        member(c, parse_double(k, v));
      };
    };
    auto flag = [&t](const std::string& name, auto member) {
      t[name] = [member](PathFollowerConfig& c, const std::string& k, const std::string& v) {
        member(c) = parse_bool(k, v);
      };
    };
    flag("horizon.enabled", [](PathFollowerConfig& c) -> bool& { return c.horizon.enabled; });
    num("horizon.stripe_count", [](PathFollowerConfig& c, double v) { c.horizon.stripe_count = int(v); });
    num("horizon.erosion_size_px", [](PathFollowerConfig& c, double v) { c.horizon.erosion_size_px = int(v); });
    num("horizon.search_fraction", [](PathFollowerConfig& c, double v) { c.horizon.search_fraction = v; });
    num("horizon.row_in_stripe", [](PathFollowerConfig& c, double v) { c.horizon.row_in_stripe = v; });
    num("blur.median_kernel_px", [](PathFollowerConfig& c, double v) { c.blur.median_kernel_px = int(v); });
    num("blur.passes", [](PathFollowerConfig& c, double v) { c.blur.passes = int(v); });
    num("segmentation.graph_k", [](PathFollowerConfig& c, double v) { c.segmentation.graph_k = v; });
    num("segmentation.graph_min_size_px",
        [](PathFollowerConfig& c, double v) { c.segmentation.graph_min_size_px = int(v); });
    num("segmentation.graph_grid_step",
        [](PathFollowerConfig& c, double v) { c.segmentation.graph_grid_step = int(v); });
    num("segmentation.quickshift_sigma", [](PathFollowerConfig& c, double v) { c.segmentation.quickshift_sigma = v; });
    num("segmentation.quickshift_tau", [](PathFollowerConfig& c, double v) { c.segmentation.quickshift_tau = v; });
    num("segmentation.quickshift_ratio", [](PathFollowerConfig& c, double v) { c.segmentation.quickshift_ratio = v; });
    num("model.roi_width_fraction", [](PathFollowerConfig& c, double v) { c.model.roi_width_fraction = v; });
    num("model.roi_height_fraction", [](PathFollowerConfig& c, double v) { c.model.roi_height_fraction = v; });
    num("model.roi_bottom_margin_fraction",
        [](PathFollowerConfig& c, double v) { c.model.roi_bottom_margin_fraction = v; });
    num("model.coverage_fraction", [](PathFollowerConfig& c, double v) { c.model.coverage_fraction = v; });
    flag("model.keep_best_if_none_covers",
         [](PathFollowerConfig& c) -> bool& { return c.model.keep_best_if_none_covers; });
    flag("model.saturation_weighted_hue",
         [](PathFollowerConfig& c) -> bool& { return c.model.saturation_weighted_hue; });
    num("model.group_threshold", [](PathFollowerConfig& c, double v) { c.model.group_threshold = v; });
    num("model.classify_threshold", [](PathFollowerConfig& c, double v) { c.model.classify_threshold = v; });
    t["model.group_min_variance"] = [](PathFollowerConfig& c, const std::string& k, const std::string& v) {
      c.model.group_min_variance = parse_triple(k, v);
    };
    t["model.classify_min_variance"] = [](PathFollowerConfig& c, const std::string& k, const std::string& v) {
      c.model.classify_min_variance = parse_triple(k, v);
    };
    num("contour.opening_diameter_fraction",
        [](PathFollowerConfig& c, double v) { c.contour.opening_diameter_fraction = v; });
    flag("contour.fill_holes", [](PathFollowerConfig& c) -> bool& { return c.contour.fill_holes; });
    flag("contour.require_roi_contact", [](PathFollowerConfig& c) -> bool& { return c.contour.require_roi_contact; });
    num("contour.min_area_fraction", [](PathFollowerConfig& c, double v) { c.contour.min_area_fraction = v; });
    num("control.alpha", [](PathFollowerConfig& c, double v) { c.control.alpha = v; });
    num("control.beta", [](PathFollowerConfig& c, double v) { c.control.beta = v; });
    num("control.row_step_px", [](PathFollowerConfig& c, double v) { c.control.row_step_px = int(v); });
    t["segmentation.method"] = [](PathFollowerConfig& c, const std::string& k, const std::string& v) {
      if (v == "graph") {
        c.segmentation.method = SegmentationMethod::kGraph;
      } else if (v == "quickshift") {
        c.segmentation.method = SegmentationMethod::kQuickShift;
      } else if (v == "opencv") {
        c.segmentation.method = SegmentationMethod::kOpenCvGraph;
      } else {
        throw UsageError("--set " + k + ": '" + v + "' is not graph, quickshift or opencv");
      }
    };
    return t;
  }();
  return table;
}

}  // namespace

void apply_override(PathFollowerConfig& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw UsageError("--set '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const auto it = setters().find(key);
  if (it == setters().end()) throw UsageError("--set: unknown key '" + key + "' (see --help)");
  it->second(config, key, value);
}

std::string override_keys() {
  std::string out;
  for (const auto& [key, setter] : setters()) out += "    " + key + "\n";
  return out;
}

std::vector<std::filesystem::path> list_images(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw UsageError("'" + dir.string() + "' is not a directory");
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (entry.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm")) {
      out.push_back(entry.path());
    }
  }
  if (ec) throw UsageError("cannot read directory '" + dir.string() + "': " + ec.message());
  if (out.empty()) throw UsageError("'" + dir.string() + "' holds no images (png, jpg, bmp, ppm)");
  std::sort(out.begin(), out.end());
  return out;
}


}  // namespace exabot::path_follower::tools
