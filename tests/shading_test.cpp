// The shading pipeline's window density against the warped-volume form the arch engine's hot
// loop uses (two implementations): the clocked machine gathers the 3x3x3 window from its
// stream, so they must agree bit for bit on any window and any fractional parts. (The shade
// has one implementation, windowShade, which sampleShade calls on the gathered window.)
#include "model/arch/shading.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace vr;

namespace {

// A warped volume of lx x rows x lz voxels from value(), the zero border outside (as
// warpVolume leaves it).
template <class Value>
WarpedVolume warpedOf(int lx, int rows, int lz, Value&& value) {
  WarpedVolume w;
  w.lx = lx;
  w.rows = rows;
  w.lz = lz;
  w.voxels.assign(size_t(w.lx + 2) * (w.rows + 2) * (w.lz + 2), 0);
  for (int z = 0; z < w.lz; ++z)
    for (int r = 0; r < w.rows; ++r)
      for (int x = 0; x < w.lx; ++x) w.voxels[w.index(x, r, z)] = uint8_t(value());
  return w;
}

}  // namespace

TEST_CASE("shading: the window's density equals the warped volume's", "[shading]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> voxel(0, 255);
  const WarpedVolume w = warpedOf(6, 5, 4, [&] { return voxel(rng); });
  for (int F : {4, 8, 12}) {
    std::uniform_int_distribution<int> frac(-(1 << (F - 1)), (1 << (F - 1)) - 1);
    for (int i = 0; i < 2000; ++i) {
      const int x = i % w.lx, row = (i / w.lx) % w.rows, z = (i / 7) % w.lz;
      const int fx = frac(rng), fz = frac(rng);
      const ShadingWindow win = windowAt(w, x, row, z);
      INFO("F " << F << " at " << x << "," << row << "," << z << " fx " << fx << " fz " << fz);
      REQUIRE(windowDensity(win, fx, fz, F) == sampleDensity(w, x, row, z, fx, fz, F));
    }
  }
}

TEST_CASE("shading: compositeAt and mipAt equal the pipeline's steps one by one", "[shading]") {
  // The arch shortcut's one-pass forms against sampleDensityAt, needsShade, gradientTerms,
  // shadeFromTerms and compositeSample (what renderRow runs): the same pixel, bit for bit,
  // and the same answer to "shaded", over random voxels (a quarter of them 0, so that
  // opacities and gradients of 0 occur), fractions, pixel states and views, for gradient
  // weights by a power of two and by another reference, and without them.
  std::mt19937 rng(17);
  const WarpedVolume w = warpedOf(7, 5, 6, [&] { return rng() % 4 == 0 ? 0u : rng() % 256; });
  const ptrdiff_t rs = ptrdiff_t(w.rowStride()), ps = ptrdiff_t(w.planeStride());
  constexpr int F = 8;
  std::uniform_int_distribution<int> frac(-(1 << (F - 1)), (1 << (F - 1)) - 1);
  ResolvedFormats fmt;
  fmt.rayFracBits = F;
  int compared = 0, shadedSeen = 0, zeroAlpha = 0;
  RenderParams pm;
  pm.mode = Mode::Mip;
  const ShadingTables mipTables = makeShadingTables(pm, fmt);
  for (float gradRef : {32.0f, 20.0f, 1.0f, 0.0f}) {  // 0: no gradient weight
    RenderParams p;
    p.mode = Mode::Composite;
    p.tf.lo = 10;
    p.tf.hi = 90;
    p.tf.alphaMax = 0.7f;
    p.tf.gradientWeighted = gradRef > 0;
    p.tf.gradRef = gradRef > 0 ? gradRef : 32.0f;
    const ShadingTables t = makeShadingTables(p, fmt);
    const CompositeConsts k(t);
    CHECK(k.gradRefPow2 == (gradRef == 32.0f || gradRef == 1.0f || gradRef == 0.0f));
    for (int view = 0; view < 4; ++view) {
      FrameSetup fs;
      fs.fmt = fmt;
      const double tx = 0.3 * view, ty = 1.1 * view;
      fs.cosX14 = int32_t(std::lround(std::cos(tx) * 16384));
      fs.tanX14 = int32_t(std::lround(std::tan(tx) * 16384));
      fs.sinY14 = int32_t(std::lround(std::sin(ty) * 16384));
      fs.cosY14 = int32_t(std::lround(std::cos(ty) * 16384));
      for (int i = 0; i < 3000; ++i) {
        const int x = int(rng() % w.lx), row = int(rng() % w.rows), z = int(rng() % w.lz);
        const int fx = i % 5 == 0 ? 0 : frac(rng), fz = i % 7 == 0 ? 0 : frac(rng);
        const uint8_t* v0 = &w.voxels[w.index(x, row, z)];
        PixelAccum px;
        // Every eleventh pixel fully opaque (its samples are shaded and change nothing).
        px.a = i % 11 == 0 ? 1u << t.accumBits : uint32_t(rng() % (1u << t.accumBits));
        px.c = uint32_t(rng() % (1u << t.accumBits));
        PixelAccum ref = px, got = px;
        const int density = sampleDensityAt(v0, ps, fx, fz, F);
        const bool refShaded = shadeAndComposite(t, ref, density, [&](uint32_t& s, float& g) {
          auto v = [&](int iz, int iy, int ix) {
            return int(v0[(iz - 1) * ps + (iy - 1) * rs + (ix - 1)]);
          };
          shadeFromTerms(gradientTerms(v, F, fx, fz), F, fs, t, s, g);
        });
        const bool gotShaded = compositeAt<F>(v0, rs, ps, fx, fz, fs, t, k, got);
        INFO("gradRef " << gradRef << " view " << view << " sample " << i);
        REQUIRE(gotShaded == refShaded);
        REQUIRE(got.c == ref.c);
        REQUIRE(got.a == ref.a);
        REQUIRE(got.done == ref.done);
        ++compared;
        shadedSeen += refShaded;
        zeroAlpha += refShaded && ref.a == px.a;
        // mip: the maximum and its done flag.
        PixelAccum mref, mgot;
        mref.maxDensity = mgot.maxDensity = uint8_t(rng() % 256);
        compositeSample(mipTables, mref, density, 0, 0.0f);
        REQUIRE(mipAt<F>(v0, ps, fx, fz, mgot) == mref.done);
        REQUIRE(mgot.maxDensity == mref.maxDensity);
      }
    }
  }
  // Each case occurred: samples shaded, not shaded, and shaded with no effect.
  CHECK(shadedSeen > 0);
  CHECK(shadedSeen < compared);
  CHECK(zeroAlpha > 0);
}
