#pragma once
// cubist-report: one self-contained HTML page of a bake (report.json and the asset), for a
// person to read at a glance: the asset drawn by the headless renderer from three sides, its
// patch layout and irregular vertices, the three heat maps with their scales, histograms of
// the per-quad distortion, the quality numbers beside the paper's rows where the model is one
// of them, the worst places, what to try, the stages and the warnings, and the input mesh beside
// the asset where it is given
// (docs/design/heat-maps.md, "The report page"). The page only shows what report.json says:
// every number on it is one of report.json's, marked with its JSON pointer (data-json), and
// the advice is report.json's own.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cubist/engine/asset.h"
#include "cubist/runtime/view.h"

namespace cubist::runtime {

struct ReportPageOptions {
  uint32_t imageSize = 384;                         // each rendering, square
  std::vector<float> azimuths = {35.0f, 155.0f, 275.0f};  // the three shaded views
  float elevation = 20.0f;
  // The input mesh, drawn beside the asset from the same sides (reference_mesh.h's formats);
  // its content must be the one report.json names. None: the page says it is not drawn.
  std::optional<std::filesystem::path> mesh;
  // Another mesh than the asset's is an error; without, the page says the mesh has changed.
  bool meshMustMatch = true;
  GpuOptions gpu;
};

// The page's HTML (images embedded as PNG data URIs). `report` is report.json of the bake that
// wrote `asset`; throws InputError naming `reportName` when it is not a cubist-report of a
// built asset, or names another mesh than the asset's metadata (or than options.mesh).
std::string reportPage(const nlohmann::json& report, const std::string& reportName, const Asset& asset,
                       const ReportPageOptions& options);

}  // namespace cubist::runtime
