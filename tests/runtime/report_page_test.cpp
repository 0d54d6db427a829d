// cubist-report's page of the fixture's bunny-small bake (sample.cubist, sample.report.json):
// every number on it is report.json's, the input mesh (report.json's path) is drawn beside the
// asset, and in headless Chromium it loads every image without a
// script or console error, and its screenshot matches tests/golden/report-page.png within the
// stated tolerance (a pixel fails above 2/255; at most 1% of them may, for the text of the
// bake's own time and memory, which change from run to run).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "image_compare.h"
#include "runtime_test_support.h"

namespace cubist::test {
namespace {

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class ReportPage : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    useTemporaryRuntimeDir();
    const std::filesystem::path dir = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output";
    page_ = runtimeOutputDir() / "report-page.html";
    std::filesystem::remove(page_);
    const ProcessResult run = runProgram(
        {CUBIST_REPORT_EXE, (dir / "sample.report.json").string(), (dir / "sample.cubist").string(), "-o", page_.string(),
         "--image-size", "256"});
    ASSERT_EQ(run.exitCode, 0) << run.out << run.err;
    std::ifstream in(dir / "sample.report.json");
    report_ = nlohmann::json::parse(in);
  }
  static std::filesystem::path page_;
  static nlohmann::json report_;
};
std::filesystem::path ReportPage::page_;
nlohmann::json ReportPage::report_;

TEST_F(ReportPage, EveryNumberIsReportJsons) {
  ASSERT_TRUE(std::filesystem::exists(page_));
  const std::string html = readText(page_);
  const std::regex marked(R"re(<span class="n" data-json="([^"]+)">([^<]+)</span>)re");
  std::size_t numbers = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), marked); it != std::sregex_iterator(); ++it) {
    const std::string pointer = (*it)[1], shown = (*it)[2];
    const nlohmann::json::json_pointer at(pointer);
    ASSERT_TRUE(report_.contains(at)) << pointer;
    const double value = report_.at(at).get<double>(), parsed = std::stod(shown);
    EXPECT_NEAR(parsed, value, 5e-6 * std::fabs(value)) << pointer << " shows " << shown;
    ++numbers;
  }
  EXPECT_GT(numbers, 100u) << "the quality table, histograms, worst places and stages";
  // The headline numbers are there, and the advice is report.json's own.
  for (const char* pointer : {"/displacement/hausdorff", "/polycube_map/angle_distortion", "/heat_maps/distance/largest",
                              "/heat_maps/angle/worst_places/0/value", "/stages/0/seconds"})
    EXPECT_NE(html.find(std::string("data-json=\"") + pointer + "\""), std::string::npos) << pointer;
  EXPECT_NE(html.find("input, azimuth 155"), std::string::npos) << "the input beside the asset";
  for (const nlohmann::json& advice : report_["advice"])
    EXPECT_NE(html.find(advice.get<std::string>().substr(0, 40)), std::string::npos) << advice;
  // Self-contained: nothing is fetched from elsewhere.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("src=\"file"), std::string::npos);
  EXPECT_EQ(std::count(html.begin(), html.end(), '\n') > 10, true);
}

#ifdef CUBIST_CHROMIUM
std::vector<std::string> chromium(const std::vector<std::string>& args) {
  std::vector<std::string> command = {CUBIST_CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                                      "--hide-scrollbars", "--enable-logging=stderr", "--v=0"};
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

TEST_F(ReportPage, LoadsInHeadlessChromiumWithoutErrors) {
  // Headless Chromium sometimes dumps the DOM before the page's load handler has run (seen on
  // CI: neither attribute in the dump). Such a dump says nothing of the page, so it is taken
  // again; a dump with the attributes is judged as it is.
  ProcessResult run;
  for (int attempt = 0; attempt < 5; ++attempt) {
    run = runProgram(chromium({"--virtual-time-budget=20000", "--dump-dom", "file://" + page_.string()}));
    ASSERT_EQ(run.exitCode, 0) << run.out << run.err;
    if ((run.out + run.err).find("data-images-ok=") != std::string::npos) break;
  }
  // The input and the asset from three sides, patches, irregular vertices, three heat maps.
  EXPECT_NE((run.out + run.err).find("data-images-ok=\"11\""), std::string::npos) << "eleven images decoded";
  EXPECT_NE((run.out + run.err).find("data-images-broken=\"0\""), std::string::npos) << "no image failed";
  EXPECT_EQ(run.err.find(":CONSOLE"), std::string::npos) << "no console message or script error:\n" << run.err;
}

TEST_F(ReportPage, ScreenshotMatchesTheGolden) {
  const std::filesystem::path shot = runtimeOutputDir() / "report-page.png";
  std::filesystem::remove(shot);
  const cubist::test::ProcessResult run =
      runProgram(chromium({"--window-size=1280,1700", "--screenshot=" + shot.string(), "file://" + page_.string()}));
  ASSERT_EQ(run.exitCode, 0) << run.out << run.err;
  ASSERT_TRUE(std::filesystem::exists(shot)) << run.out << run.err;
  const std::filesystem::path golden = std::filesystem::path(CUBIST_SOURCE_DIR) / "tests/golden/report-page.png";
  const char* update = std::getenv("CUBIST_UPDATE_GOLDENS");
  if (update && std::string(update) == "1") {
    std::filesystem::copy_file(shot, golden, std::filesystem::copy_options::overwrite_existing);
    return;
  }
  ImageTolerance tolerance;
  tolerance.maxFailingFraction = 0.01;
  tolerance.maxMeanError = 1.0 / 255.0;
  const ImageComparison comparison = compareToGolden(shot, golden, tolerance, runtimeOutputDir(), "report-page");
  EXPECT_TRUE(comparison.passed) << comparison.summary;
  std::cout << comparison.summary << '\n';
}
#else
TEST_F(ReportPage, LoadsInHeadlessChromiumWithoutErrors) {
  GTEST_SKIP() << "chromium is not installed (tools/bootstrap installs it)";
}
#endif

}  // namespace
}  // namespace cubist::test
