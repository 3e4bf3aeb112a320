// The final 2D warp: its DDA and bilinear pipeline, a clock at a time.
#include "model/machine/final_warp.h"

namespace vr::machine {

using namespace sc_core;

FinalWarp::FinalWarp(const sc_module_name& name, FrameContext& ctx, ScreenBuffer& screen)
    : sc_module(name),
      clk("clk"),
      screen_done("screen_done"),
      frame_done("frame_done"),
      ctx_(ctx),
      screen_(screen),
      busy_sig_("busy"),
      row_sig_("row") {
  SC_METHOD(clock);
  sensitive << clk.pos();
  dont_initialize();
}

void FinalWarp::begin() {
  setup_ = setupFinalWarp(ctx_.view.warpAngle, ctx_.width, ctx_.formats);
  // The screen buffer is not written while the warp reads it: the frame's pixels, as the
  // address generator reads them, stand for the bank reads of every clock.
  source_ = screen_.turned(ctx_);
  out_.assign(source_.size(), 0);
  posCol_ = rowCol_ = setup_.startCol;
  posRow_ = rowRow_ = setup_.startRow;
  col_ = row_ = 0;
  drain_ = kFinalWarpLatency;
  busy_ = true;
  ctx_.stats.warp2dCycles = 0;
}

void FinalWarp::clock() {
  ++edges_;
  if (!busy_) {
    if (ctx_.frame < 0 || doneFrame_ == ctx_.frame || screen_done.read() != ctx_.frame) return;
    begin();
  }
  ++ctx_.stats.warp2dCycles;
  // Up to warp2dPixels output pixels a clock, in raster order.
  const int side = setup_.side;
  for (int k = 0; k < ctx_.config.warp2dPixels && row_ < side; ++k) {
    out_[size_t(row_) * side + col_] = finalWarpPixel(setup_, source_.data(), posCol_, posRow_);
    posCol_ += setup_.cosQ;
    posRow_ -= setup_.sinQ;
    if (++col_ < side) continue;
    col_ = 0;
    ++row_;
    rowCol_ += setup_.sinQ;
    rowRow_ += setup_.cosQ;
    posCol_ = rowCol_;
    posRow_ = rowRow_;
  }
  busy_sig_.write(true);
  row_sig_.write(row_);
  if (row_ < side) return;
  // The pipeline drains: the last pixel reaches the output after the latency.
  if (drain_-- > 0) return;
  screen_.storeWarped(out_);
  busy_ = false;
  busy_sig_.write(false);
  doneFrame_ = ctx_.frame;
  frame_done.write(ctx_.frame);
}

void FinalWarp::traceTo(sc_trace_file* tf, const std::string& prefix) {
  sc_trace(tf, busy_sig_, prefix + "busy");
  sc_trace(tf, row_sig_, prefix + "row");
}

}  // namespace vr::machine
