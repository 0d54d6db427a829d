#pragma once
// What a bake's bytes depend on, for a build cache (docs/asset-build.md): the files it reads,
// by content; the settings that shape its outputs; the Cubist version. It is made from the
// settings and the input files alone, so a cache can key a bake before running it
// (cubist-bake --cache-key) and find the same record in the report after it.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cubist/baker/pipeline/bake_settings.h"

namespace cubist {

struct BakeInputFile {
  std::string role;    // "mesh", "polycube", "strokes", "morph_mesh", "morph_strokes", "morph_weights"
  std::string target;  // the morph target's name, for the morph_* roles
  std::filesystem::path path;
};

// Every file the settings make the bake read, in a fixed order: the mesh, the polycube, the
// strokes, then per morph target its mesh, strokes and weights.
std::vector<BakeInputFile> bakeInputFiles(const BakeSettings& settings);

// The settings that shape the outputs, spelled one way: two bakes given the same values in
// other words (a default written out, a flag in another order) get the same JSON. Left out,
// because they never change a byte: the paths, the thread count, progress, and the extra
// files for people (--debug-dir, --export-*).
nlohmann::json bakeOptions(const BakeSettings& settings);

// {"cubist_version", "inputs": [{"role", ["target",] "path", "content_hash"}], "options",
// "options_hash", "key"}. The key hashes the version, the options' hash and the inputs' roles
// and hashes (not their paths). Throws InputError naming a file it cannot read.
nlohmann::json bakeCacheRecord(const BakeSettings& settings);

}  // namespace cubist
