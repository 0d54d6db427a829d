#pragma once
// Output files appear whole or not at all: write to a temporary file beside the target,
// flush it to disk, then rename it over the target (rename is atomic within a filesystem).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

namespace cubist {

// Throws InputError naming `path` and the system's reason when it cannot be written.
void writeFileAtomically(const std::filesystem::path& path, std::span<const uint8_t> bytes);
void writeFileAtomically(const std::filesystem::path& path, std::string_view text);

}  // namespace cubist
