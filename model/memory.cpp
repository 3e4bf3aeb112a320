// The coordinate swap as a write-address generator.
#include "model/memory.h"

namespace vr {

void storeSwapped(const Volume& world, const CoordinateSwap& swap, LimitedVolume& out) {
  const std::array<int, 3> worldDims{world.nx, world.ny, world.nz};
  out.dims = swap.limitedDims(worldDims);
  out.voxels.resize(world.voxels.size());
  // Each limited axis a contributes (flip ? L_a - 1 - w : w) * stride_a to the address, w
  // the world coordinate it takes: per world axis, an offset and a signed stride.
  const int64_t strideLimited[3] = {1, out.dims[0], int64_t(out.dims[0]) * out.dims[1]};
  int64_t base = 0, strideWorld[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    int w = swap.worldAxis[a];
    if (swap.flip[a]) {
      base += int64_t(out.dims[a] - 1) * strideLimited[a];
      strideWorld[w] = -strideLimited[a];
    } else {
      strideWorld[w] = strideLimited[a];
    }
  }
  // The incrementor: world order, x fastest.
  size_t src = 0;
  for (int k = 0; k < world.nz; ++k)
    for (int j = 0; j < world.ny; ++j) {
      int64_t addr = base + j * strideWorld[1] + k * strideWorld[2];
      for (int i = 0; i < world.nx; ++i, addr += strideWorld[0])
        out.voxels[addr] = world.voxels[src++];
    }
}

}  // namespace vr
