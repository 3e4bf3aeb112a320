// The final 2D warp (project issue 14): after the screen buffer holds a frame, it turns the
// image by the view's remaining angle (at most 45 degrees; the screen buffer's address
// generator has applied the quarter turn) with bilinear resampling, in its own clock domain
// (warp2d_mhz), `warp2dPixels` output pixels a clock. Its DDA steps two source-position
// registers along a row and two row-start registers down the rows; each pixel's datapath
// reads four pixels of the screen buffer (2 x 2 interleaved banks) and interpolates
// (model/arch/final_warp.h, the arch engine's arithmetic). The frame ends when its last
// pixel leaves the pipeline: its clocks are in the frame time.
#pragma once

#include <cstdint>
#include <systemc>
#include <vector>

#include "model/arch/final_warp.h"
#include "model/machine/frame_context.h"
#include "model/machine/screen_buffer.h"

namespace vr::machine {

class FinalWarp : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk;         // the final warp's clock
  sc_core::sc_in<int> screen_done;  // the rendering pipelines: last frame fully composited
  sc_core::sc_out<int> frame_done;  // last frame whose upright image is out

  SC_HAS_PROCESS(FinalWarp);
  FinalWarp(const sc_core::sc_module_name& name, FrameContext& ctx, ScreenBuffer& screen);

  uint64_t edges() const { return edges_; }
  void traceTo(sc_core::sc_trace_file* tf, const std::string& prefix);

 private:
  void clock();  // SC_METHOD on clk.pos()
  void begin();  // load the frame's registers (the DSP's values) and the source
  FrameContext& ctx_;
  ScreenBuffer& screen_;
  FinalWarpSetup setup_;
  std::vector<uint8_t> source_, out_;
  bool busy_ = false;
  int doneFrame_ = -1;
  int col_ = 0, row_ = 0;  // the next output pixel
  int drain_ = 0;          // clocks until the last pixel leaves the pipeline
  // The DDA: the source position of the next pixel, and of its row's first pixel.
  int64_t posCol_ = 0, posRow_ = 0, rowCol_ = 0, rowRow_ = 0;
  uint64_t edges_ = 0;
  sc_core::sc_signal<bool> busy_sig_;
  sc_core::sc_signal<int> row_sig_;
};

}  // namespace vr::machine
