// The arch shortcut's block walk (model/arch/row_shortcut.h): the blocks and the steps at
// which a ray enters each next one, against stepping the ray's registers one step at a time.
#include "model/arch/row_shortcut.h"

#include <catch2/catch.hpp>
#include <random>

using namespace vr;

TEST_CASE("row_shortcut: the block walk meets the blocks the ray's steps meet", "[shortcut]") {
  std::mt19937 rng(23);
  constexpr int F = 8, lx = 70, lz = 90;
  int walked = 0, signs[3] = {0, 0, 0};
  for (int shift : {2, 3, 4}) {
    for (int i = 0; i < 400; ++i) {
      // Increments of at most one voxel, dz > 0; dx of either sign or 0.
      const int32_t dz = 1 + int32_t(rng() % (1 << F));
      const int32_t dx = i % 9 == 0 ? 0 : int32_t(rng() % (2 * (1 << F) + 1)) - (1 << F);
      const BlockSteps s(F, shift, dx, dz);
      RayRegs ray;
      ray.rx = int32_t(rng() % (lx << F));
      ray.rz = int32_t(rng() % (lz << F));
      ray.active = true;
      const int64_t count = raySampleCount(ray, dx, dz, lx, lz, F);
      REQUIRE(count > 0);
      const int64_t k0 = int64_t(rng() % uint64_t(count));
      const int S = F + shift;
      auto blockAt = [&](int64_t k, int& bx, int& bz) {
        bx = int((int64_t(ray.rx) + k * dx) >> S);
        bz = int((int64_t(ray.rz) + k * dz) >> S);
      };
      BlockWalk walk(s, ray, k0);
      for (int64_t k = k0; k < count; walk.advance(s)) {
        int bx, bz;
        blockAt(k, bx, bz);
        INFO("shift " << shift << " ray " << i << " dx " << dx << " dz " << dz << " step " << k);
        REQUIRE(walk.bx == bx);
        REQUIRE(walk.bz == bz);
        // The first step in another block (count: none before the ray leaves).
        int64_t e = k + 1;
        for (int cx, cz; e < count; ++e) {
          blockAt(e, cx, cz);
          if (cx != bx || cz != bz) break;
        }
        REQUIRE(std::min(count, walk.next()) == e);
        k = e;
        ++walked;
      }
      ++signs[dx < 0 ? 0 : dx == 0 ? 1 : 2];
    }
  }
  CHECK(walked > 4000);  // 5359 blocks with this seed: the walk ran, not a vacuous loop
  CHECK(signs[0] > 0);
  CHECK(signs[1] > 0);
  CHECK(signs[2] > 0);
}
