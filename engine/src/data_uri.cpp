#include "cubist/engine/data_uri.h"

namespace cubist {

std::string base64(std::span<const uint8_t> bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const bool second = i + 1 < bytes.size(), third = i + 2 < bytes.size();
    const uint32_t n = uint32_t(bytes[i]) << 16 | (second ? uint32_t(bytes[i + 1]) << 8 : 0u) |
                       (third ? uint32_t(bytes[i + 2]) : 0u);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += second ? kAlphabet[(n >> 6) & 63] : '=';
    out += third ? kAlphabet[n & 63] : '=';
  }
  return out;
}

std::string base64DataUri(std::string_view mediaType, std::span<const uint8_t> bytes) {
  return "data:" + std::string(mediaType) + ";base64," + base64(bytes);
}

}  // namespace cubist
