#include "cubist/engine/chunk_file.h"

#include <xxhash.h>

#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cstdio>

#include "cubist/engine/error.h"

namespace cubist {

using namespace chunk_layout;

std::string ChunkTag::str() const {
  std::string out;
  for (const char c : chars) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f && c != '\\') {
      out += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned>(byte));
      out += escaped;
    }
  }
  return out;
}

uint64_t chunkChecksum(std::span<const uint8_t> bytes) {
  return XXH3_64bits(bytes.data(), bytes.size());
}

void appendU32(std::vector<uint8_t>& out, uint32_t value) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<uint8_t>(value >> shift));
}

void appendU64(std::vector<uint8_t>& out, uint64_t value) {
  for (int shift = 0; shift < 64; shift += 8) out.push_back(static_cast<uint8_t>(value >> shift));
}

void appendF32(std::vector<uint8_t>& out, float value) {
  appendU32(out, std::bit_cast<uint32_t>(value));
}

uint32_t loadU32(const uint8_t* bytes) {
  uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = (value << 8) | bytes[i];
  return value;
}

uint64_t loadU64(const uint8_t* bytes) {
  uint64_t value = 0;
  for (int i = 7; i >= 0; --i) value = (value << 8) | bytes[i];
  return value;
}

float loadF32(const uint8_t* bytes) { return std::bit_cast<float>(loadU32(bytes)); }

std::string hex(uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%" PRIx64, value);
  return text;
}

void throwDamaged(const std::string& sourceName, const std::string& what,
                  const std::string& detail, const char* remedy) {
  throw InputError(sourceName + ": " + what + " (" + detail + "); " + remedy);
}

void ChunkWriter::add(ChunkTag tag, std::span<const uint8_t> payload) {
  CUBIST_ASSERT(body_.size() % kAlignment == 0, "chunks start aligned");
  const std::size_t start = body_.size();
  body_.insert(body_.end(), tag.chars.begin(), tag.chars.end());
  appendU32(body_, 0);  // reserved
  appendU64(body_, payload.size());
  body_.insert(body_.end(), payload.begin(), payload.end());
  body_.resize(body_.size() + paddingAfter(payload.size()), 0);
  const uint64_t checksum =
      chunkChecksum(std::span<const uint8_t>(body_).subspan(start, body_.size() - start));
  appendU64(body_, checksum);
  ++chunkCount_;
}

std::vector<uint8_t> ChunkWriter::finish(uint32_t version) const {
  std::vector<uint8_t> out(kMagic.begin(), kMagic.end());
  out.reserve(kHeaderSize + body_.size());
  appendU32(out, version);
  appendU32(out, kByteOrderMark);
  appendU32(out, chunkCount_);
  appendU32(out, 0);  // reserved
  appendU64(out, kHeaderSize + body_.size());
  appendU64(out, 0);  // reserved
  appendU64(out, chunkChecksum(out));
  CUBIST_ASSERT(out.size() == kHeaderSize, "header layout");
  out.insert(out.end(), body_.begin(), body_.end());
  return out;
}

namespace {

// Everything up to the chunks. The magic and version come first and are checked before the
// checksum, so that a file of another version is named as such rather than as damaged.
uint32_t checkHeader(std::span<const uint8_t> bytes, const std::string& sourceName,
                     uint32_t supportedVersion) {
  const std::size_t magicBytes = std::min(bytes.size(), kMagic.size());
  if (!std::equal(kMagic.begin(), kMagic.begin() + static_cast<std::ptrdiff_t>(magicBytes),
                  bytes.begin())) {
    throwDamaged(sourceName, "is not a .cubist asset",
                 "its first bytes are not the magic \"CUBIST\\0\\0\"",
                 "check the path, or re-bake the asset");
  }
  if (bytes.size() < kHeaderSize) {
    throwDamaged(sourceName, "file is truncated",
                 std::to_string(bytes.size()) + " bytes, the header alone takes " +
                     std::to_string(kHeaderSize));
  }
  const uint32_t version = loadU32(&bytes[8]);
  if (version != supportedVersion) {
    throwDamaged(sourceName, "format version " + std::to_string(version) + " is not supported",
                 "this build reads version " + std::to_string(supportedVersion) + " only",
                 "re-bake the asset with this build's cubist-bake");
  }
  const uint32_t byteOrder = loadU32(&bytes[12]);
  if (byteOrder != kByteOrderMark) {
    throwDamaged(sourceName, "header byte-order mark is wrong",
                 "read " + hex(byteOrder) + ", expected " + hex(kByteOrderMark));
  }
  const uint64_t stored = loadU64(&bytes[kHeaderChecksumOffset]);
  const uint64_t computed = chunkChecksum(bytes.first(kHeaderChecksumOffset));
  if (stored != computed) {
    throwDamaged(sourceName, "header checksum mismatch",
                 "stored " + hex(stored) + ", computed " + hex(computed));
  }
  if (loadU32(&bytes[20]) != 0 || loadU64(&bytes[32]) != 0) {
    throwDamaged(sourceName, "header reserved fields are not zero",
                 "a writer of version " + std::to_string(version) + " always writes zero");
  }
  const uint64_t declaredSize = loadU64(&bytes[24]);
  if (declaredSize > bytes.size()) {
    throwDamaged(sourceName, "file is truncated",
                 "header says " + std::to_string(declaredSize) + " bytes, file has " +
                     std::to_string(bytes.size()));
  }
  if (declaredSize < bytes.size()) {
    throwDamaged(sourceName, "file has trailing data",
                 std::to_string(bytes.size()) + " bytes, header says " +
                     std::to_string(declaredSize));
  }
  const uint32_t chunkCount = loadU32(&bytes[16]);
  if (chunkCount > (bytes.size() - kHeaderSize) / kMinChunkSize) {
    throwDamaged(sourceName, "header chunk count is impossible",
                 std::to_string(chunkCount) + " chunks cannot fit in " +
                     std::to_string(bytes.size()) + " bytes");
  }
  return chunkCount;
}

std::string where(uint32_t index, std::size_t offset) {
  return "chunk #" + std::to_string(index) + " at offset " + hex(offset) + ": ";
}

// Reads the chunk at `offset`; every size is compared against the bytes that remain, by
// subtraction, so that no size (however large) can wrap around.
Chunk readChunk(std::span<const uint8_t> bytes, std::size_t offset, uint32_t index,
                const std::string& sourceName) {
  const std::size_t remaining = bytes.size() - offset;
  if (remaining < kChunkHeaderSize + kChecksumSize) {
    throwDamaged(sourceName, "chunk #" + std::to_string(index) + " is truncated",
                 "at offset " + hex(offset) + ", " + std::to_string(remaining) +
                     " bytes remain, a chunk takes at least " + std::to_string(kMinChunkSize));
  }
  Chunk chunk;
  chunk.offset = offset;
  std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(offset), 4, chunk.tag.chars.begin());
  const uint64_t payloadSize = loadU64(&bytes[offset + 8]);
  const std::size_t room = remaining - kChunkHeaderSize - kChecksumSize;
  const std::size_t padding = paddingAfter(payloadSize);
  if (payloadSize > room || padding > room - payloadSize) {
    throwDamaged(sourceName, "chunk '" + chunk.tag.str() + "' size is impossible",
                 where(index, offset) + "payload of " + std::to_string(payloadSize) +
                     " bytes, " + std::to_string(room) + " bytes remain");
  }
  const std::size_t checked = kChunkHeaderSize + payloadSize + padding;
  const uint64_t stored = loadU64(&bytes[offset + checked]);
  const uint64_t computed = chunkChecksum(bytes.subspan(offset, checked));
  if (stored != computed) {
    throwDamaged(sourceName, "chunk '" + chunk.tag.str() + "' checksum mismatch",
                 where(index, offset) + "stored " + hex(stored) + ", computed " + hex(computed));
  }
  if (loadU32(&bytes[offset + 4]) != 0) {
    throwDamaged(sourceName, "chunk '" + chunk.tag.str() + "' reserved field is not zero",
                 where(index, offset) + "read " + hex(loadU32(&bytes[offset + 4])));
  }
  chunk.payload = bytes.subspan(offset + kChunkHeaderSize, payloadSize);
  return chunk;
}

}  // namespace

std::vector<Chunk> parseChunkFile(std::span<const uint8_t> bytes, const std::string& sourceName,
                                  uint32_t supportedVersion) {
  const uint32_t chunkCount = checkHeader(bytes, sourceName, supportedVersion);
  std::vector<Chunk> chunks;
  chunks.reserve(chunkCount);  // bounded by the file size in checkHeader
  std::size_t offset = kHeaderSize;
  for (uint32_t index = 0; index < chunkCount; ++index) {
    chunks.push_back(readChunk(bytes, offset, index, sourceName));
    const Chunk& chunk = chunks.back();
    offset += kChunkHeaderSize + chunk.payload.size() + paddingAfter(chunk.payload.size()) +
              kChecksumSize;
  }
  if (offset != bytes.size()) {
    throwDamaged(sourceName, "file has data after its last chunk",
                 std::to_string(bytes.size() - offset) + " bytes after " +
                     std::to_string(chunkCount) + " chunks");
  }
  return chunks;
}

}  // namespace cubist
