// The bake's report page (report_page.h).
#include "report_page.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <span>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cubist/engine/chunk_file.h"
#include "cubist/engine/data_uri.h"
#include "cubist/engine/error.h"
#include "reference_mesh.h"

namespace cubist::runtime {
namespace {

using nlohmann::json;

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The image as a PNG data URI (written through writePng into a private temporary folder).
std::string pngDataUri(const RgbaImage& image) {
  std::string folder = (std::filesystem::temp_directory_path() / "cubist-report-XXXXXX").string();
  if (!::mkdtemp(folder.data())) throw InputError("cannot make a temporary folder for the report's images");
  const std::filesystem::path png = std::filesystem::path(folder) / "image.png";
  std::string bytes;
  try {
    writePng(png, image);
    std::ifstream in(png, std::ios::binary);
    std::ostringstream read;
    read << in.rdbuf();
    bytes = read.str();
  } catch (...) {
    std::filesystem::remove_all(folder);
    throw;
  }
  std::filesystem::remove_all(folder);
  return base64DataUri("image/png", std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

// A number of report.json at `pointer`, as the page shows it (6 significant digits), marked
// with its pointer so that a test can check it against the file.
std::string number(const json& report, const std::string& pointer) {
  const json::json_pointer at(pointer);
  if (!report.contains(at) || !report.at(at).is_number()) return "<span class=\"missing\">-</span>";
  char text[40];
  if (report.at(at).is_number_integer())
    std::snprintf(text, sizeof(text), "%lld", static_cast<long long>(report.at(at).get<int64_t>()));
  else
    std::snprintf(text, sizeof(text), "%.6g", report.at(at).get<double>());
  return "<span class=\"n\" data-json=\"" + escape(pointer) + "\">" + text + "</span>";
}

std::string text(const json& report, const std::string& pointer) {
  const json::json_pointer at(pointer);
  return report.contains(at) && report.at(at).is_string() ? escape(report.at(at).get<std::string>()) : "-";
}

// The paper's Table 2 rows (Garcia et al., TVCG 2013) by the mesh file's stem.
struct PaperRow {
  const char* stem;
  const char* name;
  double angle, area, hausdorff;
};
constexpr PaperRow kPaper[] = {{"stanford-bunny", "Bunny", 1.01, 1.13, 0.0072},
                               {"armadillo", "Armadillo", 1.16, 1.18, 0.0054},
                               {"3holes", "Holes 3", 1.10, 1.18, 0.0045}};

std::string figure(const std::string& uri, const std::string& caption) {
  return "<figure><img src=\"" + uri + "\" alt=\"" + escape(caption) + "\"><figcaption>" + escape(caption) +
         "</figcaption></figure>\n";
}

// A histogram of report.json's bins at `pointer` (edges, counts) as inline SVG bars.
std::string histogram(const json& report, const std::string& pointer, const char* title, const char* unit) {
  const json::json_pointer at(pointer);
  if (!report.contains(at)) return "";
  const json& h = report.at(at);
  const std::size_t bins = h["counts"].size();
  std::size_t most = 1;
  for (const json& c : h["counts"]) most = std::max(most, c.get<std::size_t>());
  const int width = 420, barWidth = int(width / std::max<std::size_t>(bins, 1)), height = 140;
  std::string svg = "<div class=\"hist\"><h3>" + std::string(title) + "</h3><svg width=\"" + std::to_string(width) +
                    "\" height=\"" + std::to_string(height + 34) + "\" role=\"img\">";
  std::string rows;
  for (std::size_t k = 0; k < bins; ++k) {
    const std::size_t count = h["counts"][k].get<std::size_t>();
    const int bar = int(double(height) * double(count) / double(most));
    const int x = int(k) * barWidth;
    char edge[32];
    std::snprintf(edge, sizeof(edge), "%g", h["edges"][k].get<double>());
    svg += "<rect x=\"" + std::to_string(x + 2) + "\" y=\"" + std::to_string(height - bar) + "\" width=\"" +
           std::to_string(barWidth - 4) + "\" height=\"" + std::to_string(bar) + "\" fill=\"#3b6fb6\"/>";
    svg += "<text x=\"" + std::to_string(x + 2) + "\" y=\"" + std::to_string(height + 14) + "\">" + edge + "</text>";
    const std::string from = pointer + "/edges/" + std::to_string(k);
    const std::string upTo = k + 1 < bins ? number(report, pointer + "/edges/" + std::to_string(k + 1)) : "&infin;";
    rows += "<tr><td>" + number(report, from) + " to " + upTo + "</td><td>" +
            number(report, pointer + "/counts/" + std::to_string(k)) + "</td></tr>";
  }
  svg += "<text x=\"0\" y=\"" + std::to_string(height + 30) + "\">" + std::string(unit) + "</text></svg>";
  return svg + "<table><tr><th>range</th><th>grid quads</th></tr>" + rows + "</table></div>\n";
}

std::string worstPlaces(const json& report, const char* measure, const char* title) {
  const std::string base = std::string("/heat_maps/") + measure + "/worst_places";
  const json::json_pointer at(base);
  if (!report.contains(at)) return "";
  std::string rows;
  for (std::size_t k = 0; k < report.at(at).size(); ++k) {
    const std::string p = base + "/" + std::to_string(k);
    rows += "<tr><td>" + number(report, p + "/value") + "</td><td>(" + number(report, p + "/position/0") + ", " +
            number(report, p + "/position/1") + ", " + number(report, p + "/position/2") + ")</td><td>" +
            number(report, p + "/base_face") + "</td><td>[" + number(report, p + "/polycube_cell/0") + ", " +
            number(report, p + "/polycube_cell/1") + ", " + number(report, p + "/polycube_cell/2") + "] " +
            text(report, p + "/square_normal") + "</td><td>" + text(report, p + "/nearest_stroke") + " (" +
            number(report, p + "/stroke_distance") + ")</td></tr>";
  }
  return "<h3>" + std::string(title) + "</h3><table><tr><th>value</th><th>position on the mesh</th><th>base face</th>"
         "<th>polycube cell</th><th>nearest stroke (distance)</th></tr>" + rows + "</table>\n";
}

// The report's own checks: a cubist-bake report of a bake that built this asset. The asset's
// input mesh content hash.
std::string checkReport(const json& report, const std::string& reportName, const Asset& asset) {
  if (!report.is_object() || report.value("format", "") != "cubist-report")
    throw InputError(reportName + ": not a cubist-bake report.json (no \"format\": \"cubist-report\")");
  if (!report.contains("heat_maps") || !report.contains("polycube_map"))
    throw InputError(reportName + ": the report is of a bake that built no asset (or one from before heat maps); "
                                  "bake again with --report");
  const json metadata = json::parse(asset.metadataJson);
  const std::string assetMesh = metadata.value("/inputs/mesh"_json_pointer, std::string());
  if (assetMesh != report.value("/mesh/content_hash"_json_pointer, std::string()))
    throw InputError(reportName + ": the report is of another mesh than the asset's (content hash " +
                     report.value("/mesh/content_hash"_json_pointer, std::string("none")) + ", the asset's " + assetMesh +
                     "); give the report.json its bake wrote");
  return assetMesh;
}

// The input mesh to draw beside the asset: --mesh where it is the file the asset was baked from.
std::optional<IndexedMesh> inputMesh(const ReportPageOptions& options, const std::string& assetMesh) {
  if (!options.mesh) return std::nullopt;
  std::ifstream in(*options.mesh, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  char hash[32];
  std::snprintf(hash, sizeof(hash), "xxh3:%016llx",
                static_cast<unsigned long long>(
                    chunkChecksum(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()))));
  if (!in.eof() && !in) throw InputError(options.mesh->string() + ": cannot read the mesh");
  if (hash != assetMesh && options.meshMustMatch)
    throw InputError(options.mesh->string() + ": not the mesh the asset was baked from (content hash " + hash +
                     ", the asset's " + assetMesh + "); give the bake's --mesh");
  if (hash == assetMesh) return readTriangleMesh(*options.mesh);
  return std::nullopt;
}

std::string pageHead(const json& report, const std::string& meshPath, uint32_t imageSize) {
  const std::string stem = std::filesystem::path(meshPath).stem().string();
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Cubist bake: " + escape(stem) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:16px;background:#fafafa;color:#222;width:1240px}"
         "figure{display:inline-block;margin:4px;text-align:center}img{display:block;width:" +
         std::to_string(imageSize) +
         "px;height:auto}"
         "table{border-collapse:collapse;margin:6px 0}td,th{border:1px solid #ccc;padding:2px 6px;font-size:13px}"
         ".hist{display:inline-block;vertical-align:top;margin-right:24px}svg text{font-size:10px}"
         ".advice li{margin:4px 0}.missing{color:#999}\n</style></head>\n<body>\n"
         "<h1>Cubist bake: " + escape(stem) + "</h1>\n<p>" + escape(std::filesystem::path(meshPath).filename().string()) +
         ": " + number(report, "/mesh/triangles") + " triangles, genus " + number(report, "/mesh/genus") + "; " +
         number(report, "/base_mesh/faces") + " base faces, " + number(report, "/base_mesh/irregular_vertices") +
         " irregular vertices; baked in " + number(report, "/total_seconds") + " s (Cubist " +
         text(report, "/cache/cubist_version") + ").</p>\n";
}

// The asset (and the input) from each azimuth, the patch layout, the irregular vertices and the
// heat maps.
std::string figuresSection(const Asset& asset, const std::optional<IndexedMesh>& input,
                           const ReportPageOptions& options) {
  RenderOptions render;
  render.width = render.height = options.imageSize;
  render.elevationDegrees = options.elevation;
  const auto draw = [&](ColorMode color, float azimuth, bool base) {
    RenderOptions o = render;
    o.color = color;
    o.azimuthDegrees = azimuth;
    o.base = base;
    return pngDataUri(renderOffscreen(asset, o, options.gpu));
  };
  std::string page = std::string("<h2>") + (input ? "The input and the asset" : "The asset") + "</h2>\n<div>";
  for (const float azimuth : options.azimuths) {
    char caption[64];
    if (input) {
      RenderOptions o = render;
      o.azimuthDegrees = azimuth;
      std::snprintf(caption, sizeof(caption), "input, azimuth %g", double(azimuth));
      page += figure(pngDataUri(renderMeshOffscreen(*input, asset, o, options.gpu)), caption);
    }
    std::snprintf(caption, sizeof(caption), "asset, azimuth %g", double(azimuth));
    page += figure(draw(ColorMode::Shaded, azimuth, false), caption);
  }
  const float front = options.azimuths.front();
  page += figure(draw(ColorMode::Patches, front, true), "patch layout: one colour per polycube square");
  page += figure(draw(ColorMode::Irregular, front, false), "irregular vertices: faces by corners of valence other than 4");
  if (!input)
    page += options.mesh ? "<p>The input mesh is not drawn: " + escape(options.mesh->filename().string()) +
                               " has changed since the bake.</p>"
                         : std::string("<p>The input mesh is not drawn (cubist-report --mesh draws it).</p>");
  page += "</div>\n<h2>Heat maps</h2>\n<div>";
  if (asset.heatMaps) {
    page += figure(draw(ColorMode::Angle, front, false), "angle distortion (viridis, 1 to 1.5)");
    page += figure(draw(ColorMode::Area, front, false), "area ratio (RdBu, 0.5x to 2x)");
    page += figure(draw(ColorMode::Distance, front, false), "distance to the input (viridis, 0 to 0.5% of the diagonal)");
  } else {
    page += "<p>The asset has no heat maps (baked with --no-heat-maps).</p>";
  }
  return page + "</div>\n";
}

// The map's numbers beside the paper's row for the same model, and the histograms.
std::string qualitySection(const json& report, const std::string& stem) {
  std::string page = "<h2>Quality</h2>\n<table><tr><th></th><th>angle distortion</th><th>area distortion</th>"
                     "<th>flipped</th><th>map distance</th><th>surface distance</th></tr>\n";
  page += "<tr><td>this bake</td><td>" + number(report, "/polycube_map/angle_distortion") + "</td><td>" +
          number(report, "/polycube_map/area_distortion") + "</td><td>" +
          number(report, "/polycube_map/flipped_elements") + "</td><td>" + number(report, "/polycube_map/hausdorff") +
          "</td><td>" + number(report, "/displacement/hausdorff") + "</td></tr>\n";
  for (const PaperRow& row : kPaper)
    if (stem == row.stem) {
      char line[256];
      std::snprintf(line, sizeof(line),
                    "<tr class=\"paper\"><td>paper: %s</td><td>%.2f</td><td>%.2f</td><td></td><td>%.4f</td><td></td></tr>\n",
                    row.name, row.angle, row.area, row.hausdorff);
      page += line;
    }
  page += "</table>\n<p>Over both diagonals of every grid quad: angle distortion " +
          number(report, "/heat_maps/angle/mean") + " on average, " + number(report, "/heat_maps/angle/largest") +
          " at worst; area " + number(report, "/heat_maps/area/mean") + " on average, " +
          number(report, "/heat_maps/area/largest") + " at worst. The surface is " +
          number(report, "/heat_maps/distance/mean") + " from the input on average and " +
          number(report, "/heat_maps/distance/largest") +
          " at worst; distances are of the mesh's bounding-box diagonal.</p>\n";
  return page + histogram(report, "/heat_maps/angle/histogram", "Angle distortion per grid quad", "angle distortion") +
         histogram(report, "/heat_maps/area/histogram", "Area ratio per grid quad", "area ratio");
}

// Advice, worst places, stages and warnings, and the script a browser check reads.
std::string adviceAndStagesSection(const json& report) {
  std::string page = "<h2>What to try</h2>\n<ul class=\"advice\">";
  const json advice = report.value("advice", json::array());
  if (advice.empty()) page += "<li>Every number is within the bar of the zero-input bakes; nothing to try.</li>";
  for (const json& line : advice) page += "<li>" + escape(line.get<std::string>()) + "</li>";
  page += "</ul>\n<h2>Worst places</h2>\n" + worstPlaces(report, "distance", "Distance to the input") +
          worstPlaces(report, "angle", "Angle distortion") + worstPlaces(report, "area", "Area distortion");
  page += "<h2>Stages</h2>\n<table><tr><th>stage</th><th>seconds</th><th>peak MiB</th></tr>";
  const json stages = report.value("stages", json::array());
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const std::string p = "/stages/" + std::to_string(k);
    page += "<tr><td>" + text(report, p + "/name") + "</td><td>" + number(report, p + "/seconds") + "</td><td>" +
            number(report, p + "/peak_memory_mib") + "</td></tr>";
  }
  page += "</table>\n<h2>Warnings</h2>\n<ul>";
  const json warnings = report.value("warnings", json::array());
  if (warnings.empty()) page += "<li>none</li>";
  for (const json& w : warnings) page += "<li>" + escape(w.get<std::string>()) + "</li>";
  page += "</ul>\n";
  // For a browser check: how many images decoded, and any script error.
  page += "<script>window.addEventListener('load',function(){var ok=0,bad=0;"
          "for(var i of document.images){if(i.complete&&i.naturalWidth>0)ok++;else bad++;}"
          "document.body.setAttribute('data-images-ok',ok);document.body.setAttribute('data-images-broken',bad);});"
          "</script>\n";
  return page;
}

}  // namespace

std::string reportPage(const json& report, const std::string& reportName, const Asset& asset,
                       const ReportPageOptions& options) {
  const std::string assetMesh = checkReport(report, reportName, asset);
  const std::string meshPath = report.value("/mesh/path"_json_pointer, std::string());
  const std::optional<IndexedMesh> input = inputMesh(options, assetMesh);
  return pageHead(report, meshPath, options.imageSize) + figuresSection(asset, input, options) +
         qualitySection(report, std::filesystem::path(meshPath).stem().string()) + adviceAndStagesSection(report) +
         "</body></html>\n";
}

}  // namespace cubist::runtime
