#pragma once
// The head every Cubist JSON input shares: a JSON object with "format" and "version".
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace cubist {

// Parses `text` as a JSON object whose "format" is `format` and "version" is `version`.
// Throws InputError naming `source` and what to do otherwise; `kind` names the file for a
// person ("polycube", "strokes").
// The whole of a JSON input file as text; InputError "<path>: <cannotOpen>" where it cannot be
// opened (each reader says what to do about its own file).
std::string readTextFile(const std::filesystem::path& path, const std::string& cannotOpen);

nlohmann::json parseVersionedJson(std::string_view text, const std::string& source, const std::string& format,
                                  int version, const std::string& kind);

}  // namespace cubist
