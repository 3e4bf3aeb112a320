// The screen buffer (paper section 5, Figure 1): one compositing accumulator per pixel,
// which the rendering pipelines fold their samples into in ray order, and the frame's image
// once the last sample is in, turned as the view decomposition says. It keeps every frame it
// produced, with what the frame measured.
#pragma once

#include <vector>

#include "model/arch/shading.h"
#include "model/machine/frame_context.h"
#include "stimuli/image.h"

namespace vr::machine {

struct FrameResult {
  Image image;
  FrameStats stats;
};

class ScreenBuffer : public sc_core::sc_module {
 public:
  explicit ScreenBuffer(const sc_core::sc_module_name& name) : sc_module(name) {}

  void reset(const FrameContext& ctx) {
    width_ = ctx.width;
    pixels_.assign(size_t(ctx.width) * ctx.height, PixelAccum{});
  }
  PixelAccum& at(int pixel, int row) { return pixels_[size_t(row) * width_ + pixel]; }
  const PixelAccum& pixel(int pixel, int row) const {
    return pixels_[size_t(row) * width_ + pixel];
  }

  Image image(const FrameContext& ctx) const {
    Image img(ctx.width, ctx.height);
    for (int row = 0; row < ctx.height; ++row)
      for (int j = 0; j < ctx.width; ++j) {
        const int col = ctx.view.screenMirror ? ctx.width - 1 - j : j;
        img.at(col, row) = pixelValue(ctx.tables, pixels_[size_t(row) * width_ + j]) / 255.0f;
      }
    return img;
  }

  // The frame is over: its image, turned, joins the frames produced.
  void finishFrame(const FrameContext& ctx, const FrameStats& stats) {
    frames_.push_back(FrameResult{image(ctx), stats});
  }
  const std::vector<FrameResult>& frames() const { return frames_; }

 private:
  std::vector<FrameResult> frames_;
  int width_ = 0;
  std::vector<PixelAccum> pixels_;
};

}  // namespace vr::machine
