// libFuzzer entry point for the asset reader: any input is refused with an InputError or
// decoded into an asset that survives a round trip; nothing else (crash, sanitizer report,
// other exception, assertion) is allowed.
//
// libFuzzer cannot forge XXH3 checksums, so mutated inputs would almost never get past
// them. Each input is therefore decoded twice: as given (header, size and checksum checks),
// and resealed, with file size, chunk count and every checksum recomputed wherever the
// layout allows, so that the schema's checks behind the checksums are fuzzed too.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"
#include "cubist/engine/error.h"

namespace {

using namespace cubist::chunk_layout;

void storeU64(std::vector<uint8_t>& bytes, std::size_t offset, uint64_t value) {
  for (std::size_t i = 0; i < 8; ++i) bytes[offset + i] = static_cast<uint8_t>(value >> (8 * i));
}

void reseal(std::vector<uint8_t>& bytes) {
  if (bytes.size() < kHeaderSize) return;
  uint32_t chunks = 0;
  std::size_t offset = kHeaderSize;
  // The same walk as the reader's, with its bounds checks: this code must not crash either.
  while (bytes.size() - offset >= kChunkHeaderSize + kChecksumSize) {
    const uint64_t size = cubist::loadU64(&bytes[offset + 8]);
    const std::size_t room = bytes.size() - offset - kChunkHeaderSize - kChecksumSize;
    const std::size_t padding = paddingAfter(size);
    if (size > room || padding > room - size) break;
    const std::size_t checked = kChunkHeaderSize + size + padding;
    storeU64(bytes, offset + checked,
             cubist::chunkChecksum(std::span(bytes).subspan(offset, checked)));
    offset += checked + kChecksumSize;
    ++chunks;
  }
  for (std::size_t i = 0; i < 4; ++i) bytes[16 + i] = static_cast<uint8_t>(chunks >> (8 * i));
  storeU64(bytes, 24, bytes.size());
  storeU64(bytes, kHeaderChecksumOffset,
           cubist::chunkChecksum(std::span(bytes).first(kHeaderChecksumOffset)));
}

bool sameAsset(const cubist::Asset& a, const cubist::Asset& b) {
  if (a.base.positions.size() != b.base.positions.size()) return false;
  for (std::size_t i = 0; i < a.base.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::bit_cast<uint32_t>(a.base.positions[i][k]) !=
          std::bit_cast<uint32_t>(b.base.positions[i][k])) {
        return false;
      }
    }
  }
  return a.base.quads == b.base.quads && a.base.quadSquare == b.base.quadSquare &&
         a.metadataJson == b.metadataJson;
}

void decode(std::span<const uint8_t> bytes) {
  cubist::Asset asset;
  try {
    asset = cubist::decodeAsset(bytes, "fuzz.cubist");
  } catch (const cubist::InputError&) {
    return;
  }
  // Whatever the reader accepts, the writer must accept and reproduce exactly.
  const std::vector<uint8_t> again = cubist::encodeAsset(asset);
  if (!sameAsset(asset, cubist::decodeAsset(again, "again.cubist"))) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  decode({data, size});
  std::vector<uint8_t> resealed(data, data + size);
  reseal(resealed);
  decode(resealed);
  return 0;
}
