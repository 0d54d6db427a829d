#include "cubist/baker/polycube/voxels.h"

namespace cubist {

BlockPieces blockPieces(const Voxels& v, const glm::ivec3& corner) {
  BlockPieces block;
  for (int b = 0; b < 8; ++b) {
    block.cells[std::size_t(b)] = corner + glm::ivec3(b & 1, (b >> 1) & 1, (b >> 2) & 1);
    block.full[std::size_t(b)] = v.at(block.cells[std::size_t(b)]);
  }
  block.label.fill(-1);
  block.pieces = {0, 0};
  for (int b = 0; b < 8; ++b) {
    if (block.label[std::size_t(b)] >= 0) continue;
    const int state = block.full[std::size_t(b)] ? 1 : 0;
    const int id = block.pieces[std::size_t(state)]++;
    std::array<int, 8> stack{b};
    int top = 1;
    block.label[std::size_t(b)] = id;
    while (top > 0) {
      const int c = stack[std::size_t(--top)];
      for (int axis = 0; axis < 3; ++axis) {
        const int n = c ^ (1 << axis);
        if (block.label[std::size_t(n)] < 0 && block.full[std::size_t(n)] == block.full[std::size_t(c)]) {
          block.label[std::size_t(n)] = id;
          stack[std::size_t(top++)] = n;
        }
      }
    }
  }
  return block;
}

}  // namespace cubist
