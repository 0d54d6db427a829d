#pragma once
// cubist-view's entry points, free of Vulkan and GLFW types so callers (the executable,
// tests) stay light. Vulkan failures throw cubist::vk::VulkanError (a std::runtime_error);
// user errors (a bad --device, an unusable asset) throw cubist::InputError.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace cubist {
struct Asset;
}

namespace cubist::runtime {

enum class ColorMode { Shaded, Patches };

struct RenderOptions {
  uint32_t width = 512;
  uint32_t height = 512;
  // Orbit camera around the centre of the asset's bounding sphere, Y up. Azimuth 0 looks
  // down -Z; positive elevation looks from above. Without a distance, the sphere is framed.
  float azimuthDegrees = 35.0f;
  float elevationDegrees = 25.0f;
  std::optional<float> distance;
  bool wireframe = false;
  ColorMode color = ColorMode::Shaded;
};

// Warnings and errors from VK_LAYER_KHRONOS_validation (and the loader), as one line each.
struct ValidationLog {
  std::vector<std::string> messages;
};

struct GpuOptions {
  // Empty: prefer a discrete, then integrated GPU with Vulkan 1.2, else a CPU device.
  // Digits: that index from --list-devices. Otherwise: a case-insensitive name substring.
  std::string device;
  bool validation = false;
  // Where validation messages go; must outlive the call. Required when validation is on.
  ValidationLog* log = nullptr;
};

// Pixels as stored in an sRGB PNG: RGBA8, rows top to bottom.
struct RgbaImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> pixels;
};

RgbaImage renderOffscreen(const Asset& asset, const RenderOptions& options, const GpuOptions& gpu);

// Throws InputError naming `path` if it cannot be written.
void writePng(const std::filesystem::path& path, const RgbaImage& image);

// Opens a window and draws until it is closed (or after `frameLimit` presented frames).
void runWindow(const Asset& asset, const RenderOptions& options, const GpuOptions& gpu,
               std::optional<uint64_t> frameLimit);

// One line per Vulkan physical device: index, name, type, API version; '*' marks the one
// that the default selection picks.
void listDevices(std::ostream& out, const GpuOptions& gpu);

}  // namespace cubist::runtime
