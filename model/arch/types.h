// The hardware's payloads: what a PE holds in its registers and what travels between PEs.
// Plain structs with native integer types (the hot loops use them); each has operator== and
// operator<< so a scoreboard can print a mismatch field by field.
#pragma once

#include <cstdint>
#include <ostream>

namespace vr {

// A warp PE's registers: the voxel V_a and its target row V_y, and whether it holds one;
// with the accuracy option vyfrac also V_y's top fraction bits V_f (0 without it).
struct WarpVoxel {
  uint8_t va = 0;
  int16_t vy = 0;
  bool valid = false;
  uint8_t vf = 0;
  bool operator==(const WarpVoxel& o) const {
    return valid == o.valid && (!valid || (va == o.va && vy == o.vy && vf == o.vf));
  }
  bool operator!=(const WarpVoxel& o) const { return !(*this == o); }
};

// A warp PE's comparator: V_y against the PE's own row Y_pe.
struct WarpCompare {
  bool eq = false, gt = false, lt = false;
  bool operator==(const WarpCompare& o) const { return eq == o.eq && gt == o.gt && lt == o.lt; }
};

// One intersection passed along the ray array (pv1 or pv2): the pixel column of the ray
// and the fractional parts of the ray's position in the voxel's cell, each in
// [-1/2, 1/2) in units of 2^-rayFracBits.
struct Intersection {
  bool valid = false;
  uint16_t pixel = 0;
  int16_t fx = 0, fz = 0;
  bool operator==(const Intersection& o) const {
    return valid == o.valid && (!valid || (pixel == o.pixel && fx == o.fx && fz == o.fz));
  }
  bool operator!=(const Intersection& o) const { return !(*this == o); }
};

constexpr int kMaxPvSlots = 4;

// What moves one ray PE per clock along a row of the ray array: the voxel of the current
// plane V_a and of the two before it V_b, V_c, its column V_x and plane V_z, and the
// intersection slots pv1, pv2 (, ...) that the rays fill. With the accuracy option vyfrac
// also each voxel's V_f (F_a, F_b, F_c: the warp's V_y fraction; 0 without).
struct RayStreamSlot {
  bool valid = false;
  // Space leaping's plane header (not a voxel: valid is false): plane vz is not sampled in
  // this pass, and a ray whose cell is in it steps on without a sample (rayPeStep).
  bool header = false;
  uint8_t va = 0, vb = 0, vc = 0;
  uint8_t fa = 0, fb = 0, fc = 0;
  uint16_t vx = 0, vz = 0;
  Intersection pv[kMaxPvSlots];
  // Every field, valid or not: an invalid slot still carries voxels (the ring's fill lap),
  // and sc_signal writes only what differs.
  bool operator==(const RayStreamSlot& o) const {
    if (valid != o.valid || header != o.header) return false;
    if (va != o.va || vb != o.vb || vc != o.vc || vx != o.vx || vz != o.vz) return false;
    if (fa != o.fa || fb != o.fb || fc != o.fc) return false;
    for (int s = 0; s < kMaxPvSlots; ++s)
      if (pv[s] != o.pv[s]) return false;
    return true;
  }
  bool operator!=(const RayStreamSlot& o) const { return !(*this == o); }
};

// A ray PE's ray registers: R_x and R_z in fixed point (rayFracBits), biased by +1/2 cell
// so that the integer part is the nearest voxel; active until the ray leaves the volume.
struct RayRegs {
  int32_t rx = 0, rz = 0;
  bool active = false;
  bool operator==(const RayRegs& o) const { return active == o.active && rx == o.rx && rz == o.rz; }
  bool operator!=(const RayRegs& o) const { return !(*this == o); }
};

inline std::ostream& operator<<(std::ostream& s, const WarpVoxel& v) {
  return s << "{va=" << int(v.va) << " vy=" << v.vy << " vf=" << int(v.vf) << " valid=" << v.valid
           << "}";
}
inline std::ostream& operator<<(std::ostream& s, const WarpCompare& c) {
  return s << "{eq=" << c.eq << " gt=" << c.gt << " lt=" << c.lt << "}";
}
inline std::ostream& operator<<(std::ostream& s, const Intersection& i) {
  return s << "{valid=" << i.valid << " pixel=" << i.pixel << " fx=" << i.fx << " fz=" << i.fz
           << "}";
}
inline std::ostream& operator<<(std::ostream& s, const RayStreamSlot& t) {
  s << "{valid=" << t.valid << " va=" << int(t.va) << " vb=" << int(t.vb) << " vc=" << int(t.vc)
    << " vx=" << t.vx << " vz=" << t.vz;
  if (t.fa | t.fb | t.fc) s << " fa=" << int(t.fa) << " fb=" << int(t.fb) << " fc=" << int(t.fc);
  for (int k = 0; k < kMaxPvSlots; ++k) s << " pv" << k + 1 << "=" << t.pv[k];
  return s << "}";
}
inline std::ostream& operator<<(std::ostream& s, const RayRegs& r) {
  return s << "{rx=" << r.rx << " rz=" << r.rz << " active=" << r.active << "}";
}

}  // namespace vr
