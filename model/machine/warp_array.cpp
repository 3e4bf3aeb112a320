// The warp array's control: credit, the ring of columns in flight, the pool of rotated columns.
#include "model/machine/warp_array.h"

#include "model/machine/cdc_fifo.h"

namespace vr::machine {

using namespace sc_core;

WarpArray::WarpArray(const sc_module_name& name, FrameContext& ctx,
                     const DoubleBufferedMemory& memory, int stages, int rows,
                     const WarpDatapathFactory& makeDatapath)
    : sc_module(name),
      clk("clk"),
      frame_active("frame_active"),
      in("in"),
      out("out"),
      datapath("datapath"),
      ctx_(ctx),
      memory_(memory),
      stages_(stages),
      rows_(rows) {
  ring_.entries.resize(size_t(stages) + 1);
  poolSlots_ = ctx.config.fifoDepth + stages + 3;  // the FIFO after it, plus two
  pool_.assign(size_t(poolSlots_) * rows, 0);
  if (ctx.formats.has(kAccuracyVyFrac)) poolFrac_.assign(pool_.size(), 0);
  datapath_ = makeDatapath(ring_);
  datapath.bind(dynamic_cast<WarpDatapathIf&>(*datapath_));
  SC_METHOD(clock);
  sensitive << clk.pos();
  dont_initialize();
}

// The bypass (Formats::skip bypass, theta_x = 0): every plane's row map is the entry shift,
// so a column goes from the input register to the output in one clock, past the PEs (which
// see bubbles). Only between frames' columns: none is in flight through the stages.
bool WarpArray::bypassClock(WarpEntry& e) {
  if (!(ctx_.frame >= 0 && ctx_.fs.warpBypass && inFlight_ == 0)) return false;
  e.valid = false;
  datapath->enter(e);
  if (in->num_available() == 0) {
    if (frame_active.read() && memory_.reading()) ++ctx_.stats.warpStarved;
    if (cdcInSync(in) > 0) ++ctx_.stats.syncMemWarpEmpty;
    return true;
  }
  if (out->num_free() == 0) {
    ++ctx_.stats.warpBackpressure;
    if (cdcReturning(out) > 0) ++ctx_.stats.syncWarpRayFull;
    return true;
  }
  ColumnRef ref;
  in->nb_read(ref);
  const uint8_t* src = memory_.column(ref.slot);
  const int* source = ctx_.sourceOfRow(ref.z);
  const int slot = poolNext_;
  poolNext_ = (poolNext_ + 1) % poolSlots_;
  uint8_t* dst = &pool_[size_t(slot) * rows_];
  for (int r = 0; r < rows_; ++r) dst[r] = source[r] >= 0 ? src[source[r]] : 0;
  ref.slot = slot;
  out->nb_write(ref);
  ++ctx_.stats.warpBypassColumns;
  return true;
}

void WarpArray::clock() {
  const uint64_t edge = ++ring_.edge;
  WarpEntry& e = ring_.entries[edge % ring_.entries.size()];
  if (bypassClock(e)) return;
  // Leave: the column that entered n + 1 edges ago, into the pool and the FIFO (the credit
  // kept room for it).
  int wrote = 0;
  if (e.valid) {
    const int slot = poolNext_;
    poolNext_ = (poolNext_ + 1) % poolSlots_;
    datapath->leave(e, &pool_[size_t(slot) * rows_],
                    poolFrac_.empty() ? nullptr : &poolFrac_[size_t(slot) * rows_]);
    if (e.ref.pass == 0 && ctx_.fs.passPlanes.empty()) {  // else counted by the DSP
      const WarpCounters& c = ctx_.planeCounts[e.ref.z];
      ctx_.stats.voxelsIn += c.voxelsIn;
      ctx_.stats.voxelsDropped += c.voxelsDropped;
      ctx_.stats.voxelsCropped += c.voxelsCropped;
    }
    ColumnRef ref = e.ref;
    ref.slot = slot;
    out->nb_write(ref);
    wrote = 1;
    --inFlight_;
  }
  // Enter: the next column if the FIFO ahead has room for it and every column in flight.
  e.valid = false;
  if (in->num_available() > 0) {
    if (out->num_free() - wrote - inFlight_ > 0) {
      in->nb_read(e.ref);
      e.valid = true;
      const uint8_t* src = memory_.column(e.ref.slot);
      e.voxels.assign(src, src + ctx_.ly);
      ++inFlight_;
    } else {
      ++ctx_.stats.warpBackpressure;
      if (out->num_free() + cdcReturning(out) - wrote - inFlight_ > 0) ++ctx_.stats.syncWarpRayFull;
    }
  } else {
    if (frame_active.read() && memory_.reading()) ++ctx_.stats.warpStarved;
    if (cdcInSync(in) > 0) ++ctx_.stats.syncMemWarpEmpty;
  }
  datapath->enter(e);
}

}  // namespace vr::machine
