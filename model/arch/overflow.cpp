// Register ranges of a frame, from the accumulations' linear growth: a register's extremes
// over a run of additions are at its ends.
#include "model/arch/overflow.h"

#include <cstdlib>

#include "model/arch/pe_types.h"
#include "model/arch/ray_array.h"

namespace vr {

uint64_t countRegisterOverflows(const FrameSetup& fs) {
  const ResolvedFormats& f = fs.fmt;
  const WarpPeWidths ww = warpPeWidths(f);
  const RayPeWidths rw = rayPeWidths(f);
  const int lx = fs.dims[0], lz = fs.dims[2];
  uint64_t n = 0;
  // V_y: rowBits + 2 integer bits with the sign and warpFracBits of fraction, planes 0..lz-1.
  for (int64_t start : fs.warpStart)
    n += !fitsSigned(start, ww.vy + f.warpFracBits) +
         !fitsSigned(start + fs.warpInc * (lz - 1), ww.vy + f.warpFracBits);
  n += !fitsSigned(fs.rayDx, rw.inc) + !fitsSigned(fs.rayDz, rw.inc);
  if (fs.rayDz <= 0) return n;
  // An active ray starts inside the volume and leaves it by one step: its registers stay in
  // [-|dx|, (lx << F) - 1 + |dx|] and [0, (lz << F) - 1 + dz]. When those ends fit, no ray
  // can overflow and the loop below would add nothing.
  const int64_t adx = std::abs(int64_t(fs.rayDx)), F = f.rayFracBits;
  if (fitsSigned(-adx, rw.reg) && fitsSigned((int64_t(lx) << F) - 1 + adx, rw.reg) &&
      fitsSigned((int64_t(lz) << F) - 1 + fs.rayDz, rw.reg))
    return n;
  for (const RayRegs& r : fs.rays) {
    if (!r.active) continue;
    const int64_t count = raySampleCount(r, fs.rayDx, fs.rayDz, lx, lz, f.rayFracBits);
    n += !fitsSigned(r.rx, rw.reg) + !fitsSigned(r.rz, rw.reg);
    n +=
        !fitsSigned(r.rx + count * fs.rayDx, rw.reg) + !fitsSigned(r.rz + count * fs.rayDz, rw.reg);
  }
  return n;
}

}  // namespace vr
