#include "cubist/engine/versioned_json.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cubist/engine/error.h"

namespace cubist {

std::string readTextFile(const std::filesystem::path& path, const std::string& cannotOpen) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": " + cannotOpen);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json parseVersionedJson(std::string_view text, const std::string& source, const std::string& format,
                                  int version, const std::string& kind) {
  const auto fail = [&](const std::string& what) { throw InputError(source + ": " + what); };
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    fail(std::string("not valid JSON (") + e.what() + "); fix the syntax");
  }
  if (!root.is_object()) fail("the top level must be a JSON object");
  const auto f = root.find("format");
  if (f == root.end()) fail("missing field 'format'; add \"format\": \"" + format + "\"");
  if (!f->is_string() || f->get<std::string>() != format)
    fail("field 'format' is " + f->dump() + ", expected \"" + format + "\"; is this a " + kind + " file?");
  const auto v = root.find("version");
  if (v == root.end()) fail("missing field 'version'; add \"version\": " + std::to_string(version));
  if (!v->is_number_integer()) fail("field 'version' must be an integer, got " + v->dump());
  if (v->get<long long>() != version)
    fail("version " + v->dump() + " is not supported (this build reads version " + std::to_string(version) +
         "); convert the file or update Cubist");
  return root;
}

}  // namespace cubist
