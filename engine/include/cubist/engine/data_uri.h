#pragma once
// RFC 2397 data URIs with RFC 4648 base64, for files that carry their binary parts inline (a
// glTF's buffer, a report page's images).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace cubist {

std::string base64(std::span<const uint8_t> bytes);
// "data:MEDIA;base64,...".
std::string base64DataUri(std::string_view mediaType, std::span<const uint8_t> bytes);

}  // namespace cubist
