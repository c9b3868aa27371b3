// The command line as a batch engine uses it (exit status, completion marker, --quiet, the
// summary), and the report's pieces (pictures, camera plot, HTML text).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/atomic_file.hpp"
#include "report/camera_plot.hpp"
#include "report/html_text.hpp"
#include "report/model_pictures.hpp"
#include "test_support.hpp"

using namespace plantrec;
namespace fs = std::filesystem;

namespace {

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(readFileBytes(p)); }

// A small scan that registers: a sorghum among boxes, 8 views on one ring.
void simulateSmallScan(const fs::path& out, int views = 8) {
  const auto r = test::runPlantrec("-q simulate --species sorghum --plant-seed 3 --seed 3 --views " + std::to_string(views) +
                                   " --rings 0.9 --radius 1.4 --scene clutter -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

// A unit cube centred on the origin, two triangles per face.
TriangleMesh unitCube() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces) m.triangles.emplace_back(f[0], f[1], f[2]), m.triangles.emplace_back(f[0], f[2], f[3]);
  return m;
}

}  // namespace

TEST(Batch, ExitStatusTellsBadInputFromNoModelFromSuccess) {
  test::TempDir dir("batch-exit");
  EXPECT_EQ(test::runPlantrec("info /no/such/scan").exit_code, 2);
  EXPECT_EQ(test::runPlantrec("frobnicate").exit_code, 2);
  EXPECT_EQ(test::runPlantrec("simulate --views 0 -o '" + (dir / "x").string() + "'").exit_code, 2);
  EXPECT_EQ(test::runPlantrec("--help").exit_code, 0);
  // Two views from opposite sides with no floor in view share no surface and no up: read fine, no
  // model. (With the floor, the turn about the plant's axis registers them: Reconstruction.
  // ViewsFarApartAroundAPlantRegisterByATurnAboutItsAxis.)
  ASSERT_EQ(test::runPlantrec("-q simulate --views 2 --rings 0.8 --scene none -o '" + (dir / "two").string() + "'").exit_code, 0);
  auto r = test::runPlantrec("reconstruct '" + (dir / "two").string() + "' -o '" + (dir / "two-out").string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no two views registered"), std::string::npos) << r.output;
  EXPECT_EQ(readJson(dir / "two-out" / "complete.json").value("status", ""), "no_model");
  EXPECT_TRUE(fs::exists(dir / "two-out" / "report.html"));  // the report says why
  // A corrupt frame: bad input, named, and no folder left behind.
  fs::copy(dir / "two", dir / "bad", fs::copy_options::recursive);
  test::writeBytes(dir / "bad" / "depth" / "000001.png", "not a PNG");
  r = test::runPlantrec("reconstruct '" + (dir / "bad").string() + "' -o '" + (dir / "bad-out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("000001.png"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad-out"));
}

TEST(Batch, AReconstructionEndsWithItsReportAndTheCompletionMarker) {
  test::TempDir dir("batch-report");
  simulateSmallScan(dir / "scan");
  const auto r = test::runPlantrec("-q reconstruct '" + (dir / "scan").string() + "' -o '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet: nothing but errors
  const nlohmann::json marker = readJson(dir / "out" / "complete.json");
  EXPECT_EQ(marker.value("status", ""), "model");
  EXPECT_EQ(marker.value("exit_code", -1), 0);
  const std::string page = readFileBytes(dir / "out" / "report.html");
  EXPECT_EQ(count(page, "src=\"data:image/png;base64,"), 5u);  // four sides and the top
  EXPECT_EQ(count(page, "<svg"), 1u);
  EXPECT_FALSE(cv::imread((dir / "out" / "model.png").string()).empty());  // the model from +x, on its own
  EXPECT_EQ(count(page, "src=\"http"), 0u);  // nothing from the network (the SVG's xmlns is a name, not a fetch)
  EXPECT_EQ(count(page, "href=\"http"), 0u);
  const nlohmann::json report = readJson(dir / "out" / "report.json");
  EXPECT_NE(page.find("data-key=\"cloud_points\">" + std::to_string(report["cloud_points"].get<size_t>()) + "<"), std::string::npos);
  // plantrec report makes the same page again from the folder alone.
  fs::remove(dir / "out" / "report.html");
  ASSERT_EQ(test::runPlantrec("report '" + (dir / "out").string() + "'").exit_code, 0);
  EXPECT_EQ(readFileBytes(dir / "out" / "report.html"), page);
}

TEST(Batch, TheSummaryHasARowPerScanAndSaysWhyAFailedOneFailed) {
  test::TempDir dir("batch-summary");
  simulateSmallScan(dir / "scans" / "a", 6);
  ASSERT_EQ(test::runPlantrec("-q reconstruct '" + (dir / "scans" / "a").string() + "' -o '" + (dir / "out" / "a").string() + "'").exit_code, 0);
  test::writeBytes(dir / "out" / "logs" / "b.log", "  load 1/6\nplantrec: error: /x/b/depth/000003.png: cannot decode image\n");
  const auto r = test::runPlantrec("summary '" + (dir / "out" / "a").string() + "' '" + (dir / "out" / "b").string() + "' --csv '" +
                                   (dir / "out" / "summary.csv").string() + "' --html '" + (dir / "out" / "summary.html").string() +
                                   "' --logs '" + (dir / "out" / "logs").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream csv(readFileBytes(dir / "out" / "summary.csv"));
  std::string header, a, b, extra;
  std::getline(csv, header), std::getline(csv, a), std::getline(csv, b);
  EXPECT_FALSE(std::getline(csv, extra));
  EXPECT_EQ(header.rfind("scan,outcome,views,registered_views,", 0), 0u) << header;
  EXPECT_EQ(a.rfind("a,model,6,6,", 0), 0u) << a;
  EXPECT_EQ(b.rfind("b,failed,", 0), 0u) << b;
  EXPECT_NE(b.find("000003.png: cannot decode image"), std::string::npos) << b;
  const std::string page = readFileBytes(dir / "out" / "summary.html");
  EXPECT_NE(page.find("href=\"a/report.html\""), std::string::npos);
  EXPECT_NE(page.find("src=\"a/model.png\""), std::string::npos);  // the model's picture, from its folder
  EXPECT_EQ(page.find("href=\"b/report.html\""), std::string::npos);  // a failed run has no report
}

TEST(Report, PicturesShowTheModelAtOneScaleFromEachSide) {
  const auto pictures = renderModelPictures(unitCube());
  ASSERT_EQ(pictures.size(), 5u);
  const double inner = 1 - 2 * ModelPictureOptions{}.margin;  // the cube spans this share of a picture
  for (const auto& p : pictures) {
    EXPECT_NEAR(p.metres_across, 1 / inner, 1e-6) << p.view;
    const cv::Mat img = cv::imdecode(p.png, cv::IMREAD_COLOR);
    ASSERT_EQ(img.cols, ModelPictureOptions{}.size_px);
    cv::Mat gray, covered;
    cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
    cv::threshold(gray, covered, 250, 1, cv::THRESH_BINARY_INV);
    EXPECT_NEAR(cv::sum(covered)[0] / double(img.total()), inner * inner, 0.01) << p.view;  // a face seen square-on
  }
  EXPECT_TRUE(renderModelPictures(TriangleMesh{}).empty());
}

TEST(Report, TheCameraPlotDrawsEveryViewAndEdgeByItsFate) {
  CameraPlot plot;
  for (int i = 0; i < 4; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(std::cos(i * M_PI / 2), std::sin(i * M_PI / 2), 0.8);
    plot.T_world_cam.push_back(T);
  }
  plot.registered = {true, true, true, false};
  plot.edges = {{1, 0, EdgeFate::Kept}, {2, 1, EdgeFate::RejectedByPoseGraph}, {3, 2, EdgeFate::RejectedBeforeIt}, {7, 0, EdgeFate::Kept}};
  const std::string svg = cameraPlotSvg(plot);
  EXPECT_EQ(count(svg, "<circle"), 4u);
  EXPECT_EQ(count(svg, "(not registered)"), 1u);
  EXPECT_EQ(count(svg, "stroke=\"#2e7d32\""), 1u);  // kept; the edge to a view that does not exist is left out
  EXPECT_EQ(count(svg, "stroke=\"#c62828\" stroke-width=\"1.5\""), 1u);
  EXPECT_EQ(count(svg, "stroke=\"#9e9e9e\""), 1u);
}

TEST(Report, HtmlTextIsEscapedAndImagesAreBase64) {
  EXPECT_EQ(html::escape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  auto bytes = [](const std::string& s) { return std::vector<unsigned char>(s.begin(), s.end()); };
  EXPECT_EQ(html::base64(bytes("")), "");  // RFC 4648's test vectors
  EXPECT_EQ(html::base64(bytes("f")), "Zg==");
  EXPECT_EQ(html::base64(bytes("fo")), "Zm8=");
  EXPECT_EQ(html::base64(bytes("foobar")), "Zm9vYmFy");
  EXPECT_EQ(html::number(NAN, 2), "&mdash;");
  EXPECT_EQ(html::number(1.005, 1), "1.0");
}
