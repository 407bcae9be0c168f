// The run-report writer (tools/report, exabot_report): the page holds every section, escapes
// every text, its frames are data URIs that decode to the images, the plots' structure, the
// worst-moment picking and the file written atomically.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exabot/report/html_report.hpp"

using namespace exabot::report;
namespace fs = std::filesystem;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

cv::Mat test_image() {
  cv::Mat img(60, 80, CV_8UC3, cv::Scalar(20, 120, 220));
  cv::rectangle(img, cv::Rect(10, 10, 30, 20), cv::Scalar(255, 255, 255), -1);
  return img;
}

Document sample_document() {
  Document d;
  d.title = "run <1> & \"two\"";
  d.subtitle = "exabot_experiment --scenario x";
  Section traj{"trajectories", "Trajectories", {"true and odometric"}, {}, {}, {}};
  Plot p;
  p.title = "xy";
  p.equal_axes = true;
  p.series.push_back({"true", "#d62728", {{0, 0}, {1, 0}, {1, 1}}, false});
  p.series.push_back({"odometry", "#d62728", {{0, 0}, {1.1, 0}, {1.2, 1}}, true});
  p.reference = {{0, 0}, {1, 1}};
  traj.plots.push_back(p);
  Section conf{"confidence", "Confidence", {}, {}, {}, {}};
  Plot c;
  c.title = "confidence";
  c.x_label = "time, s";
  c.y_label = "confidence";
  c.series.push_back({"nav", "#1f77b4", {{0, 0.5}, {1, 0.7}, {2, NAN}, {3, 0.2}, {4, 0.3}}, false});
  c.y_lines = {0.19};
  conf.plots.push_back(c);
  Section frames{"frames", "Worst moments", {}, {}, {}, {}};
  frames.frames.push_back({"t 1.0 s <worst>", encode_jpeg(test_image())});
  Section params{"parameters", "Parameters", {}, {}, {}, {}};
  params.tables.push_back({"p", {"parameter", "value"}, {{"a.b", "1"}, {"c", "<script>alert(1)</script>"}}});
  d.sections = {traj, conf, frames, params};
  return d;
}

}  // namespace

// GIVEN a document with the four kinds of content WHEN rendered THEN every section is there in
// order, each plot is one inline SVG, the page loads nothing from elsewhere
TEST(RenderHtml, HoldsEverySectionAndNothingExternal) {
  const std::string html = render_html(sample_document());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  std::size_t last = 0;
  for (const char* id : {"trajectories", "confidence", "frames", "parameters"}) {
    const std::size_t at = html.find(std::string("<section id=\"") + id + "\">");
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_GT(at, last) << id << " out of order";
    last = at;
  }
  EXPECT_EQ(count(html, "<svg xmlns"), 2u);
  EXPECT_EQ(count(html, "<img "), 1u);
  EXPECT_EQ(count(html, "<tr>"), 3u);  // header + 2 rows
  for (const char* external : {"http://", "https://", "src=\"/", "<link", "<script"}) {
    std::string scan = html;
    // The SVG namespace is a name, not a load.
    for (std::size_t p; (p = scan.find("http://www.w3.org/2000/svg")) != std::string::npos;) scan.erase(p, 26);
    EXPECT_EQ(scan.find(external), std::string::npos) << external;
  }
  EXPECT_EQ(html.rfind("</html>\n"), html.size() - 8);
}

// GIVEN texts with markup characters WHEN rendered THEN they appear escaped, never as markup
TEST(RenderHtml, EscapesEveryText) {
  const std::string html = render_html(sample_document());
  EXPECT_NE(html.find("<title>run &lt;1&gt; &amp; &quot;two&quot;</title>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("t 1.0 s &lt;worst&gt;"), std::string::npos);
  EXPECT_EQ(escape_xml("a'b\"c<d>e&f"), "a&#39;b&quot;c&lt;d&gt;e&amp;f");
}

// GIVEN a frame WHEN rendered THEN its data URI decodes to a JPEG of the same size and content
TEST(RenderHtml, FrameDataUriDecodesToTheImage) {
  const std::string html = render_html(sample_document());
  const std::string key = "src=\"data:image/jpeg;base64,";
  const std::size_t at = html.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = html.find('"', at + key.size());
  const std::string bytes = base64_decode(html.substr(at + key.size(), end - at - key.size()));
  const cv::Mat decoded = cv::imdecode(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(decoded.empty());
  EXPECT_EQ(decoded.cols, 80);
  EXPECT_EQ(decoded.rows, 60);
  const cv::Vec3b inside = decoded.at<cv::Vec3b>(20, 25), outside = decoded.at<cv::Vec3b>(50, 70);
  EXPECT_GT(inside[0], 230);   // the white rectangle
  EXPECT_LT(outside[0], 60);   // blue channel of the background (20)
}

// GIVEN byte strings of every length mod 3 WHEN encoded and decoded THEN they round-trip; RFC 4648
// test vectors; a bad character is refused
TEST(Base64, RoundTripsAndRefusesBadText) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  std::string all;
  for (int i = 0; i < 256; ++i) all += static_cast<char>(i);
  for (std::size_t n = 0; n < 7; ++n) EXPECT_EQ(base64_decode(base64_encode(all.substr(0, 250 + n))), all.substr(0, 250 + n));
  EXPECT_THROW(base64_decode("Zm9v!"), ReportError);
  EXPECT_EQ(data_uri("image/jpeg", "foo"), "data:image/jpeg;base64,Zm9v");
}

// GIVEN a table row shorter than its header WHEN rendered THEN ReportError names the table
TEST(RenderHtml, RefusesARaggedTable) {
  Document d;
  Section s{"parameters", "Parameters", {}, {}, {}, {}};
  s.tables.push_back({"params", {"a", "b"}, {{"only one"}}});
  d.sections.push_back(s);
  try {
    render_html(d);
    FAIL() << "no error";
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find("params"), std::string::npos) << e.what();
  }
}

// GIVEN a trajectory plot and a value plot WHEN drawn THEN one polyline per unbroken run of
// points (a NaN breaks the line), the reference, the dashed series, a legend row per name
TEST(SvgPlot, PolylinesLegendAndGaps) {
  const Document d = sample_document();
  const std::string traj = svg_plot(d.sections[0].plots[0]);
  EXPECT_EQ(count(traj, "<polyline"), 3u);  // reference + 2 series
  EXPECT_NE(traj.find(">true<"), std::string::npos);
  EXPECT_NE(traj.find(">odometry<"), std::string::npos);
  EXPECT_NE(traj.find("stroke-dasharray=\"6,4\""), std::string::npos);
  EXPECT_NE(traj.find("grid 1 m"), std::string::npos);
  const std::string value = svg_plot(d.sections[1].plots[0]);
  EXPECT_EQ(count(value, "<polyline"), 2u);  // the NaN splits the series
  EXPECT_NE(value.find(">time, s<"), std::string::npos);
  EXPECT_NE(value.find("stroke-dasharray=\"2,3\""), std::string::npos);  // the 0.19 line
  EXPECT_EQ(value.rfind("</svg>"), value.size() - 7);
}

// GIVEN ranges WHEN ticked THEN 1/2/5 x 10^k steps inside the range
TEST(SvgPlot, NiceTicks) {
  EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const std::vector<double> fractions = nice_ticks(0.03, 0.97, 5), want{0.2, 0.4, 0.6, 0.8};
  ASSERT_EQ(fractions.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(fractions[i], want[i], 1e-12);
  EXPECT_EQ(nice_ticks(-3, 3, 3), (std::vector<double>{-2, 0, 2}));
  EXPECT_TRUE(nice_ticks(1, 1).empty());
  EXPECT_TRUE(nice_ticks(0, NAN).empty());
}

// GIVEN scores with a bad stretch, a failure (+inf) and NaNs WHEN the worst are picked THEN the
// failure first, then the highest of each stretch, never two within the separation, never NaN
TEST(WorstIndices, HighestApartAndNeverNan) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> score{0.1, 0.9, 0.95, 0.92, 0.2, NAN, 0.3, inf, 0.1, 0.5, NAN};
  EXPECT_EQ(worst_indices(score, 3, 2), (std::vector<std::size_t>{7, 2, 9}));
  EXPECT_EQ(worst_indices(score, 2, 1), (std::vector<std::size_t>{7, 2}));
  EXPECT_EQ(worst_indices({NAN, NAN}, 2, 1).size(), 0u);
  EXPECT_EQ(worst_indices(score, 100, 1).size(), 9u);  // every finite or infinite score, once
}

// GIVEN a small grey frame WHEN annotated THEN it is scaled up to the width, has the text band
// on top and stays colour
TEST(AnnotateFrame, ScalesAndAddsTheBand) {
  const cv::Mat grey(24, 32, CV_8UC1, cv::Scalar(128));
  const cv::Mat out = annotate_frame(grey, {"line one", "line two"}, cv::Scalar(0, 0, 255), 320);
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.cols, 320);
  EXPECT_EQ(out.rows, 240 + 2 * 18 + 6);
  EXPECT_EQ(out.at<cv::Vec3b>(out.rows - 10, 160), cv::Vec3b(128, 128, 128));  // the image
  EXPECT_EQ(out.at<cv::Vec3b>(0, 160), cv::Vec3b(0, 0, 255));                  // the border
  EXPECT_THROW(encode_jpeg(cv::Mat()), ReportError);
}

// GIVEN a folder that does not exist WHEN the report is written THEN DIR/report.html holds the
// page; a folder that cannot be made is a ReportError naming it
TEST(WriteReport, WritesReportHtmlAtomically) {
  const fs::path dir = fs::temp_directory_path() / ("exabot_report_test_" + std::to_string(::getpid())) / "sub";
  const fs::path file = write_report(dir, sample_document());
  EXPECT_EQ(file, dir / "report.html");
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), render_html(sample_document()));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);  // no temporary left
  fs::remove_all(dir.parent_path());
  EXPECT_THROW(write_report("/proc/exabot_no_such_dir/x", sample_document()), ReportError);
}
