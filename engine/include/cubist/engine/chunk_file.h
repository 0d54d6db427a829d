#pragma once
// The generic chunk container under the .cubist asset: a fixed header, then tagged,
// size-prefixed, checksummed chunks. It knows nothing about meshes; asset.cpp gives the
// chunks their meaning. Everything on disk is little-endian and written field by field.
//
//   header (48 bytes)
//     0  magic          8 bytes  "CUBIST\0\0"
//     8  version        u32      format version (the reader supports exactly one)
//    12  byte order     u32      0x01020304 (reads 0x04030201 if written big-endian)
//    16  chunk count    u32
//    20  reserved       u32      0
//    24  file size      u64      total bytes, header included
//    32  reserved       u64      0
//    40  checksum       u64      XXH3-64 of bytes 0..39
//   chunk (starts 16-byte aligned, so its payload is 16-byte aligned too)
//     0  tag            4 ASCII characters
//     4  reserved       u32      0
//     8  payload size   u64
//    16  payload        `payload size` bytes
//        padding        zero bytes, so that the chunk ends 16-byte aligned
//        checksum       u64      XXH3-64 of everything from the tag to the padding
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cubist {

// A four-character chunk tag, e.g. chunkTag("BPOS").
struct ChunkTag {
  std::array<char, 4> chars{};
  friend bool operator==(const ChunkTag&, const ChunkTag&) = default;
  std::string str() const;  // printable, with non-printable bytes escaped as \xNN
};

consteval ChunkTag chunkTag(const char (&text)[5]) {
  return ChunkTag{{text[0], text[1], text[2], text[3]}};
}

namespace chunk_layout {
inline constexpr std::array<uint8_t, 8> kMagic = {'C', 'U', 'B', 'I', 'S', 'T', 0, 0};
inline constexpr uint32_t kByteOrderMark = 0x01020304u;
inline constexpr std::size_t kHeaderSize = 48;
inline constexpr std::size_t kHeaderChecksumOffset = 40;
inline constexpr std::size_t kChunkHeaderSize = 16;
inline constexpr std::size_t kChecksumSize = 8;
inline constexpr std::size_t kAlignment = 16;
// An empty payload still takes its header, 8 bytes of padding and its checksum.
inline constexpr std::size_t kMinChunkSize = 32;

// Zero bytes between a payload of `payloadSize` bytes and the chunk's checksum.
constexpr std::size_t paddingAfter(uint64_t payloadSize) {
  // Reduce first, so that no payload size (even 2^64 - 1) wraps around.
  const uint64_t used = (payloadSize % kAlignment + kChecksumSize) % kAlignment;
  return static_cast<std::size_t>((kAlignment - used) % kAlignment);
}
}  // namespace chunk_layout

uint64_t chunkChecksum(std::span<const uint8_t> bytes);  // XXH3-64, seed 0

// Little-endian encoding of the scalar types payloads are made of.
void appendU32(std::vector<uint8_t>& out, uint32_t value);
void appendU64(std::vector<uint8_t>& out, uint64_t value);
void appendF32(std::vector<uint8_t>& out, float value);
uint32_t loadU32(const uint8_t* bytes);
uint64_t loadU64(const uint8_t* bytes);
float loadF32(const uint8_t* bytes);

// Collects chunks in order and lays out the file.
class ChunkWriter {
public:
  void add(ChunkTag tag, std::span<const uint8_t> payload);
  std::vector<uint8_t> finish(uint32_t version) const;

private:
  std::vector<uint8_t> body_;  // the chunks, already laid out
  uint32_t chunkCount_ = 0;
};

// A chunk of a parsed file; `payload` points into the bytes given to parseChunkFile.
struct Chunk {
  ChunkTag tag;
  std::span<const uint8_t> payload;
  uint64_t offset = 0;  // of the chunk's tag in the file, for messages
};

// Checks the header, every size (against the bytes that remain) and every checksum,
// including those of chunks with tags the caller does not know. Throws InputError naming
// `sourceName` for anything else than a complete, undamaged file of `supportedVersion`.
std::vector<Chunk> parseChunkFile(std::span<const uint8_t> bytes, const std::string& sourceName,
                                  uint32_t supportedVersion);

// The one-line message every damaged-file error uses:
// "<source>: <what> (<detail>); <remedy>".
[[noreturn]] void throwDamaged(const std::string& sourceName, const std::string& what,
                               const std::string& detail,
                               const char* remedy = "the file is damaged, re-bake the asset");

std::string hex(uint64_t value);  // "0x1f", for messages

}  // namespace cubist
