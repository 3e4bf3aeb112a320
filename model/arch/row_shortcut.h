// The simulator's shortcut in the arch engine's ray array (docs/architecture.md, "The
// simulator's shortcuts"): what a row needs to jump the samples that cannot change a pixel
// and to take its geometric counters without walking every sample. The machine is the same
// either way; VRSIM_NO_SHORTCUTS=1 walks every sample (walkRow) instead.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include "model/arch/dsp_initialiser.h"
#include "model/arch/ray_array.h"
#include "model/arch/warp_array.h"

namespace vr {

// One ray-array row's blocks of kBlock planes by kBlock columns: the largest warped voxel a
// sample whose cell lies in the block can read for its density (the block's cells and a
// one-voxel border in x and z, the bilinear footprint; with vyfrac also the rows either
// side). A density is a convex combination of those voxels, so it is at most that maximum.
struct RowBlocks {
  static constexpr int kShift = 3, kBlock = 1 << kShift;
  int nbx = 0, nbz = 0;
  std::vector<uint8_t> block;  // nbz x nbx
  std::vector<uint8_t> plane;  // scratch: per plane, the bricks' maxima
  bool any = false;            // some block holds a non-zero voxel
  uint8_t at(int x, int z) const { return block[size_t(z >> kShift) * nbx + (x >> kShift)]; }
  // rowBox: the blocks whose maximum reaches `from` lie in columns bx0..bx1 and planes
  // bz0..bz1 of blocks (bx0 > bx1: none).
  int bx0 = 0, bx1 = -1, bz0 = 0, bz1 = -1;
};

// The blocks of ray-array row `row` of a warped volume (rowsToo: vyfrac's rows either side).
void buildRowBlocks(const WarpedVolume& w, int row, bool rowsToo, RowBlocks& b);

// The box of the blocks of b whose maximum is at least `from` (the blocks not inert for a
// pixel before its first sample: any other is inert for the whole ray, a pixel's bound only
// rising in mip).
void rowBox(RowBlocks& b, int from);

// A row's geometric counters (samples, slots, runs: everything walkRow counts but the early
// ray termination's cuts), which depend only on its rays and its passes' plane limits, not on
// the data: walked once with walkRow and kept while the next row's rays and limits are the
// same (rows of a view with theta_x = 0, or of one pass of a skip plan).
struct RowGeometry {
  static constexpr int64_t kNone = std::numeric_limits<int64_t>::max();
  bool valid = false;
  std::vector<RayRegs> rays;  // the key: the row's rays ...
  std::vector<int> limits;    // ... and each pass's R_z limit
  RowCounters counters;       // the row's own (maxPerVoxelRay of this row alone)
  // Per pixel column: the index of the ray's first sample that lies in the same cell as the
  // one before it (kNone: none).
  std::vector<int64_t> firstRepeat;
  std::vector<int64_t> index;  // scratch
  std::vector<int> prevCell;   // scratch
};

// The geometry of `row`: g itself, refreshed when the row's rays or limits differ from the
// ones it holds.
const RowGeometry& rowGeometry(const FrameSetup& fs, int row, RowScratch& scratch, RowGeometry& g);

// Whether no voxel of any pass of `row` can receive more than `slots` samples, from exact
// integer tests on the rays' registers (false: not proven, walk the row). With 2 dz >= 1 cell
// a ray samples a cell at most twice, in consecutive samples p, p + d (d = (dx, dz)); two
// rays whose cross products with d differ by at least |dx| + |dz| cells never share a cell;
// so when the active rays of a pass are ordered along their cross products with that gap
// between every second one, a cell meets at most two neighbouring rays, and a loss needs one
// ray's two samples and a sample q of its neighbour in one cell: q - p = O + m d and
// q - p - d = O + (m - 1) d, both shorter than a cell in x and z, for O the difference of the
// two rays' starts and some integer m. No such m (either way round): nothing is lost.
bool rowCannotLoseSlots(const FrameSetup& fs, int row, std::vector<int>& activeScratch);

// Division by a frame constant d > 0 without a divider: the quotient from a double
// reciprocal, corrected by one step either way (exact for |a| < 2^40).
struct ConstDivider {
  int64_t d = 1;
  double inv = 1.0;
  explicit ConstDivider(int64_t divisor = 1) : d(divisor), inv(1.0 / double(divisor)) {}
  // floor(a / d) for a >= 0.
  int64_t floorOf(int64_t a) const {
    int64_t q = int64_t(double(a) * inv);
    if ((q + 1) * d <= a)
      ++q;
    else if (q * d > a)
      --q;
    return q;
  }
  // ceil(a / d) for a > 0, and 0 for a <= 0 (as raySampleCount's ceilDiv).
  int64_t ceilOf(int64_t a) const { return a <= 0 ? 0 : floorOf(a - 1) + 1; }
};

// raySampleCount with the frame's dividers.
struct RaySteps {
  int32_t dx = 0, dz = 1;
  ConstDivider byDx, byDz;
  RaySteps(int32_t dx_, int32_t dz_)
      : dx(dx_), dz(dz_), byDx(dx_ == 0 ? 1 : std::abs(dx_)), byDz(dz_) {}
  int64_t count(const RayRegs& r, int lx, int lz, int F) const {
    if (!r.active) return 0;
    int64_t k = byDz.ceilOf((int64_t(lz) << F) - r.rz);
    if (dx > 0) k = std::min(k, byDx.ceilOf((int64_t(lx) << F) - r.rx));
    if (dx < 0) k = std::min(k, byDx.floorOf(r.rx) + 1);
    return k;
  }
};

// The steps [first, end) of a ray's `count` samples that can lie in the row's box of blocks
// (a superset, one step wider either side: the walk tests each block inside it anyway).
struct RayBoxSteps {
  int64_t first = 0, end = 0;
};
inline RayBoxSteps rayBoxSteps(const RowBlocks& b, const RaySteps& s, const RayRegs& ray, int F,
                               int64_t count) {
  RayBoxSteps r;
  if (b.bx0 > b.bx1 || count <= 0) return r;
  const int shift = F + RowBlocks::kShift;
  const int64_t rx = ray.rx, rz = ray.rz;
  const int64_t x0 = int64_t(b.bx0) << shift, x1 = int64_t(b.bx1 + 1) << shift;
  const int64_t z0 = int64_t(b.bz0) << shift, z1 = int64_t(b.bz1 + 1) << shift;
  // R_z grows: inside from the first step at z0 to the first at z1.
  int64_t first = s.byDz.ceilOf(z0 - rz), end = s.byDz.ceilOf(z1 - rz);
  if (s.dx > 0) {
    first = std::max(first, s.byDx.ceilOf(x0 - rx));
    end = std::min(end, s.byDx.ceilOf(x1 - rx));
  } else if (s.dx < 0) {  // R_x falls: inside from the first step below x1 to the first below x0
    if (rx >= x1) first = std::max(first, s.byDx.floorOf(rx - x1) + 1);
    end = std::min(end, rx >= x0 ? s.byDx.floorOf(rx - x0) + 1 : 0);
  } else if (rx < x0 || rx >= x1) {
    end = 0;
  }
  r.first = std::max<int64_t>(0, first - 1);
  r.end = std::min(count, end + 1);
  if (r.end < r.first) r.end = r.first;
  return r;
}

// A ray's steps block by block, with a divider only at its start: the steps at which it next
// enters a new plane and a new column of blocks (side M = 2^(F + shift) register units),
// each moved on by the quotient and remainder of M by the increment, in exact integers.
// |dx|, dz <= M, so a step crosses at most one side along each axis.
struct BlockSteps {
  int shift = 0;  // F + the blocks' shift
  int64_t M = 1, dx = 0, dz = 1, adx = 0;
  int64_t qz = 0, rz = 0, qx = 0, rx = 0;  // M = qz dz + rz = qx |dx| + rx
  BlockSteps(int F, int blockShift, int32_t dx_, int32_t dz_)
      : shift(F + blockShift),
        M(int64_t(1) << (F + blockShift)),
        dx(dx_),
        dz(dz_),
        adx(std::abs(int64_t(dx_))) {
    qz = M / dz;
    rz = M % dz;
    if (adx > 0) {
      qx = M / adx;
      rx = M % adx;
    }
  }
};
struct BlockWalk {
  static constexpr int64_t kNever = std::numeric_limits<int64_t>::max();
  int bx = 0, bz = 0;           // the block of the current step
  int64_t kz = 0, kx = kNever;  // the first steps in the next block plane and column
  int64_t remZ = 0, remX = 0;   // kz dz - (z side - R_z start); for x likewise (see next)
  // At step k0 of the ray (inside the volume: registers >= 0).
  BlockWalk(const BlockSteps& s, const RayRegs& ray, int64_t k0) {
    const int64_t x0 = ray.rx, z0 = ray.rz, xk = x0 + k0 * s.dx, zk = z0 + k0 * s.dz;
    bx = int(xk >> s.shift);
    bz = int(zk >> s.shift);
    const int64_t side = int64_t(1) << s.shift;      // a block's side (multiplied: bx may be -1)
    const int64_t nz = int64_t(bz + 1) * side - z0;  // > 0
    kz = (nz + s.dz - 1) / s.dz;
    remZ = kz * s.dz - nz;
    if (s.dx > 0) {
      const int64_t nx = int64_t(bx + 1) * side - x0;
      kx = (nx + s.dx - 1) / s.dx;
      remX = kx * s.dx - nx;
    } else if (s.dx < 0) {  // the first step below the block's low side: floor(n / |dx|) + 1
      const int64_t nx = x0 - int64_t(bx) * side;  // >= 0
      kx = nx / s.adx + 1;
      remX = nx - (kx - 1) * s.adx;
    }
  }
  // The first step past the current block.
  int64_t next() const { return std::min(kz, kx); }
  // Into the next block.
  void advance(const BlockSteps& s) {
    const int64_t e = next();
    if (kz == e) {
      ++bz;
      kz += s.qz;
      remZ -= s.rz;
      if (remZ < 0) {
        remZ += s.dz;
        ++kz;
      }
    }
    if (kx == e) {
      kx += s.qx;
      if (s.dx > 0) {
        ++bx;
        remX -= s.rx;
        if (remX < 0) {
          remX += s.adx;
          ++kx;
        }
      } else {
        --bx;
        remX += s.rx;
        if (remX >= s.adx) {
          remX -= s.adx;
          ++kx;
        }
      }
    }
  }
};

// The index of a ray's first sample in the cell of the one before it, among its first
// `limit` samples (RowGeometry::kNone: none).
inline int64_t firstRepeatOf(const RayRegs& ray, int32_t dx, int32_t dz, int64_t limit, int F) {
  int32_t rx = ray.rx, rz = ray.rz;
  int px = cellOf(rx, F), pz = cellOf(rz, F);
  for (int64_t k = 1; k < limit; ++k) {
    rx += dx;
    rz += dz;
    const int x = cellOf(rx, F), z = cellOf(rz, F);
    if (x == px && z == pz) return k;
    px = x;
    pz = z;
  }
  return RowGeometry::kNone;
}

}  // namespace vr
