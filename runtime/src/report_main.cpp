// cubist-report: the page of a bake (report_page.h) from its report.json and asset.
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cubist/engine/atomic_file.h"
#include "cubist/engine/error.h"
#include "report_page.h"

int main(int argc, char** argv) {
  CLI::App app("cubist-report: one self-contained HTML page of a bake, from its report.json and asset", "cubist-report");
  std::string reportPath, assetPath, output, device;
  app.add_option("report", reportPath, "the report.json cubist-bake --report wrote")->required();
  app.add_option("asset", assetPath, "the asset that bake wrote")->required();
  app.add_option("-o,--output", output, "the HTML page to write")->required();
  uint32_t imageSize = cubist::runtime::ReportPageOptions{}.imageSize;
  app.add_option("--image-size", imageSize, "each rendering's width and height in pixels")
      ->check(CLI::Range(64u, 2048u))
      ->capture_default_str();
  std::string mesh;
  app.add_option("--mesh", mesh,
                 "the bake's input mesh (OFF, OBJ or cubist-mesh-reference's PLY), drawn beside the asset; default: "
                 "report.json's mesh path where that file is the same mesh");
  app.add_option("--device", device, "Vulkan device: index or name substring (as cubist-view's)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "cubist-report: error: " << e.what() << " (see --help)\n";
    return 1;
  }
  try {
    std::ifstream in(reportPath);
    if (!in) throw cubist::InputError(reportPath + ": cannot open the report");
    nlohmann::json report;
    try {
      report = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& error) {
      throw cubist::InputError(reportPath + ": not valid JSON (" + error.what() + "); give the report.json of a bake");
    }
    const cubist::Asset asset = cubist::readAsset(assetPath);
    cubist::runtime::ReportPageOptions options;
    options.gpu.device = device;
    options.imageSize = imageSize;
    if (!mesh.empty()) {
      options.mesh = mesh;
    } else if (report.contains("/mesh/path"_json_pointer) && report["mesh"]["path"].is_string()) {
      // The report's path, where it still holds that mesh (an edited or moved file is left out).
      const std::filesystem::path path = report["mesh"]["path"].get<std::string>();
      std::string ext = path.extension().string();
      if (std::filesystem::is_regular_file(path) && (ext == ".off" || ext == ".obj" || ext == ".OFF" || ext == ".OBJ")) {
        options.mesh = path;
        options.meshMustMatch = false;
      }
    }
    cubist::writeFileAtomically(output, cubist::runtime::reportPage(report, reportPath, asset, options));
    std::cout << output << '\n';
  } catch (const std::exception& e) {
    std::cerr << "cubist-report: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
