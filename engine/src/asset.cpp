// The .cubist asset schema on top of the chunk container (chunk_file.h): which chunks an
// asset has, how each payload is laid out, and what must hold between them.
//
// Adding a chunk: give it a tag, an encode and a decode function below, one row in kSchema,
// and (when it refers to other chunks) its checks in findInconsistency.
#include "cubist/engine/asset.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cubist/engine/chunk_file.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

// Where a payload came from, so that decoders can say what is wrong with it.
class Payload {
public:
  Payload(const Chunk& chunk, const std::string& sourceName)
      : chunk_(chunk), sourceName_(sourceName) {}

  // How many elements of `elementSize` bytes the payload holds; refuses a partial one.
  std::size_t count(std::size_t elementSize, const char* elementName) const {
    if (chunk_.payload.size() % elementSize != 0) {
      fail("size is not a whole number of elements",
           std::to_string(chunk_.payload.size()) + " bytes, each " + elementName + " takes " +
               std::to_string(elementSize));
    }
    return chunk_.payload.size() / elementSize;
  }
  const uint8_t* at(std::size_t byteOffset, std::size_t length) const {
    CUBIST_ASSERT(length <= chunk_.payload.size() && byteOffset <= chunk_.payload.size() - length,
                  "decoders read inside the payload they counted");
    return chunk_.payload.data() + byteOffset;
  }
  std::string_view text() const {
    return {reinterpret_cast<const char*>(chunk_.payload.data()), chunk_.payload.size()};
  }
  [[noreturn]] void fail(const std::string& what, const std::string& detail) const {
    throwDamaged(sourceName_, "chunk '" + chunk_.tag.str() + "' " + what, detail);
  }

private:
  const Chunk& chunk_;
  const std::string& sourceName_;
};

// ---- BPOS: base mesh positions, 3 x float32 each ----
void encodePositions(const Asset& asset, std::vector<uint8_t>& out) {
  for (const glm::vec3& p : asset.base.positions) {
    appendF32(out, p.x);
    appendF32(out, p.y);
    appendF32(out, p.z);
  }
}
void decodePositions(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(12, "3 x float32 position");
  asset.base.positions.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const uint8_t* p = payload.at(12 * i, 12);
    asset.base.positions[i] = {loadF32(p), loadF32(p + 4), loadF32(p + 8)};
  }
}

// ---- BQAD: base mesh quads, 4 x uint32 position indices each ----
void encodeQuads(const Asset& asset, std::vector<uint8_t>& out) {
  for (const auto& quad : asset.base.quads) {
    for (const uint32_t v : quad) appendU32(out, v);
  }
}
void decodeQuads(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(16, "4 x uint32 quad");
  asset.base.quads.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const uint8_t* q = payload.at(16 * i, 16);
    for (std::size_t k = 0; k < 4; ++k) asset.base.quads[i][k] = loadU32(q + 4 * k);
  }
}

// ---- BQSQ: per base quad, the polycube surface square it came from, uint32 each ----
void encodeQuadSquare(const Asset& asset, std::vector<uint8_t>& out) {
  for (const uint32_t square : asset.base.quadSquare) appendU32(out, square);
}
void decodeQuadSquare(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(4, "uint32 square index");
  asset.base.quadSquare.resize(count);
  for (std::size_t i = 0; i < count; ++i) asset.base.quadSquare[i] = loadU32(payload.at(4 * i, 4));
}

// ---- META: the metadata JSON object, UTF-8 text without a terminator ----
void encodeMetadata(const Asset& asset, std::vector<uint8_t>& out) {
  out.insert(out.end(), asset.metadataJson.begin(), asset.metadataJson.end());
}
void decodeMetadata(const Payload& payload, Asset& asset) {
  asset.metadataJson = std::string(payload.text());
}

struct ChunkSchema {
  ChunkTag tag;
  const char* contents;  // for messages
  bool required;
  void (*encode)(const Asset&, std::vector<uint8_t>&);
  void (*decode)(const Payload&, Asset&);
};

// In file order. Tags not listed here are skipped by readers (after their checksum).
constexpr ChunkSchema kSchema[] = {
    {chunkTag("META"), "metadata", true, encodeMetadata, decodeMetadata},
    {chunkTag("BPOS"), "base mesh positions", true, encodePositions, decodePositions},
    {chunkTag("BQAD"), "base mesh quads", true, encodeQuads, decodeQuads},
    {chunkTag("BQSQ"), "base quad squares", true, encodeQuadSquare, decodeQuadSquare},
};

std::string formatVec3(const glm::vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "%g, %g, %g", static_cast<double>(p.x),
                static_cast<double>(p.y), static_cast<double>(p.z));
  return text;
}

struct Problem {
  std::string what;
  std::string detail;
};

std::optional<Problem> metadataProblem(const std::string& text) {
  // nlohmann's lexer takes a NUL byte for the end of the input, so "{}\0anything" would pass.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    return Problem{"metadata is not valid JSON", "NUL byte at offset " + std::to_string(nul)};
  }
  // accept() validates without building a document, so deep nesting costs no recursion.
  if (!nlohmann::json::accept(text.begin(), text.end())) {
    std::string reason = "not valid JSON";
    try {  // parsed again only for the parser's account of where it went wrong
      const nlohmann::json document = nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& error) {
      const std::string_view message = error.what();  // "[json.exception...] parse error..."
      const std::size_t prefix = message.find("] ");
      reason = message.substr(prefix == std::string_view::npos ? 0 : prefix + 2, 160);
    }
    return Problem{"metadata is not valid JSON", reason};
  }
  // Valid JSON is not empty, and its first character says what the top-level value is.
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (text[first] != '{') {
    return Problem{"metadata is not a JSON object",
                   "it starts with '" + text.substr(first, 1) + "'"};
  }
  return std::nullopt;
}

// What must hold in every asset, whoever wrote it.
std::optional<Problem> findInconsistency(const Asset& asset) {
  const AssetBaseMesh& base = asset.base;
  for (std::size_t i = 0; i < base.positions.size(); ++i) {
    const glm::vec3& p = base.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return Problem{"base mesh position " + std::to_string(i) + " is not finite", formatVec3(p)};
    }
  }
  for (std::size_t i = 0; i < base.quads.size(); ++i) {
    for (const uint32_t v : base.quads[i]) {
      if (v >= base.positions.size()) {
        return Problem{"base mesh quad " + std::to_string(i) + " refers to a missing position",
                       "index " + std::to_string(v) + ", the mesh has " +
                           std::to_string(base.positions.size()) + " positions"};
      }
    }
  }
  if (base.quadSquare.size() != base.quads.size()) {
    return Problem{"base quad squares do not match the quads",
                   std::to_string(base.quadSquare.size()) + " squares for " +
                       std::to_string(base.quads.size()) + " quads"};
  }
  return metadataProblem(asset.metadataJson);
}

[[noreturn]] void throwSystem(const std::filesystem::path& path, const char* what, int error) {
  throw InputError(path.string() + ": cannot " + what + " (" + std::strerror(error) + ")");
}

std::vector<uint8_t> readWholeFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throwSystem(path, "open the asset", errno);
  struct ::stat info {};
  const bool statted = ::fstat(fd, &info) == 0;
  if (!statted || !S_ISREG(info.st_mode)) {
    const int error = !statted ? errno : S_ISDIR(info.st_mode) ? EISDIR : EINVAL;
    ::close(fd);
    throwSystem(path, "read the asset", error);
  }
  std::vector<uint8_t> bytes(static_cast<std::size_t>(info.st_size));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;  // 0: the file shrank while we read it
      ::close(fd);
      throwSystem(path, "read the asset", error);
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return bytes;
}

// Writes `bytes` to `fd` and flushes them to disk; returns 0 or the errno of the failure.
int writeAndSync(int fd, std::span<const uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    done += static_cast<std::size_t>(n);
  }
  return ::fsync(fd) == 0 ? 0 : errno;
}

}  // namespace

std::vector<uint8_t> encodeAsset(const Asset& asset) {
  const std::optional<Problem> problem = findInconsistency(asset);
  CUBIST_ASSERT(!problem, problem ? (problem->what + " (" + problem->detail + ")").c_str() : "");
  ChunkWriter writer;
  std::vector<uint8_t> payload;
  for (const ChunkSchema& schema : kSchema) {
    payload.clear();
    schema.encode(asset, payload);
    writer.add(schema.tag, payload);
  }
  return writer.finish(kAssetFormatVersion);
}

Asset decodeAsset(std::span<const uint8_t> bytes, const std::string& sourceName) {
  const std::vector<Chunk> chunks = parseChunkFile(bytes, sourceName, kAssetFormatVersion);
  Asset asset;
  std::optional<uint32_t> seenAt[std::size(kSchema)];
  for (uint32_t index = 0; index < chunks.size(); ++index) {
    const Chunk& chunk = chunks[index];
    const auto* schema = std::find_if(std::begin(kSchema), std::end(kSchema),
                                      [&](const ChunkSchema& s) { return s.tag == chunk.tag; });
    if (schema == std::end(kSchema)) continue;  // written by a newer baker: not ours to read
    std::optional<uint32_t>& seen = seenAt[schema - std::begin(kSchema)];
    if (seen) {
      throwDamaged(sourceName, "chunk '" + chunk.tag.str() + "' appears twice",
                   "chunks #" + std::to_string(*seen) + " and #" + std::to_string(index));
    }
    seen = index;
    schema->decode(Payload(chunk, sourceName), asset);
  }
  for (std::size_t i = 0; i < std::size(kSchema); ++i) {
    if (kSchema[i].required && !seenAt[i]) {
      throwDamaged(sourceName, "chunk '" + kSchema[i].tag.str() + "' is missing",
                   std::string("it holds the ") + kSchema[i].contents);
    }
  }
  if (const std::optional<Problem> problem = findInconsistency(asset)) {
    throwDamaged(sourceName, problem->what, problem->detail);
  }
  return asset;
}

Asset readAsset(const std::filesystem::path& path) {
  return decodeAsset(readWholeFile(path), path.string());
}

void writeAsset(const std::filesystem::path& path, const Asset& asset) {
  const std::vector<uint8_t> bytes = encodeAsset(asset);
  // Beside the target, so that the rename stays within one filesystem and is atomic.
  const std::filesystem::path temporary =
      path.string() + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throwSystem(path, "create the asset's temporary file", errno);
  int error = writeAndSync(fd, bytes);
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && ::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    throwSystem(path, "write the asset", error);
  }
  // Make the rename itself durable. The asset is already complete at `path`, so a
  // filesystem that cannot sync directories is no reason to fail.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)::fsync(dir);
    ::close(dir);
  }
}

}  // namespace cubist
