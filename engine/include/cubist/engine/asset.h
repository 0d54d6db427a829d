#pragma once
// The .cubist asset (DESIGN.md, "The asset"): a fixed header, then tagged chunks, each with
// its size and an XXH3-64 checksum. Readers verify every size and checksum before they use a
// byte; writers write a temporary file and rename it into place.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace cubist {

inline constexpr uint32_t kAssetFormatVersion = 1;

// The coarse all-quad base mesh S_0 (counter-clockwise quads seen from outside).
struct AssetBaseMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<uint32_t, 4>> quads;
  // Per quad: the polycube surface square it came from (for colouring by patch / face).
  std::vector<uint32_t> quadSquare;
};

struct Asset {
  AssetBaseMesh base;
  // JSON text: inputs' content hashes, bake settings, metrics. Always a JSON object.
  std::string metadataJson = "{}";
};

// Throws InputError naming `path` on any I/O failure. Atomic: either the whole file appears
// at `path` or nothing changes there.
void writeAsset(const std::filesystem::path& path, const Asset& asset);
std::vector<uint8_t> encodeAsset(const Asset& asset);

// Throws InputError (naming `sourceName` and what is damaged) for any file that is not a
// complete, undamaged asset of a supported version. Never reads out of bounds.
Asset readAsset(const std::filesystem::path& path);
Asset decodeAsset(std::span<const uint8_t> bytes, const std::string& sourceName);

}  // namespace cubist
