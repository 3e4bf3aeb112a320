// The warp PE: registers on the rising edge through warpPeStep, comparator combinational.
#include "model/pe/warp_pe.h"

#include <sstream>

#include "model/arch/warp_array.h"

namespace vr {

using namespace sc_core;

WarpPe::WarpPe(const sc_module_name& name, int ype, const WarpPeWidths& w)
    : sc_module(name),
      clk("clk"),
      in_below("in_below"),
      in_straight("in_straight"),
      in_above("in_above"),
      sel_below("sel_below"),
      sel_straight("sel_straight"),
      sel_above("sel_above"),
      v("v"),
      cmp("cmp"),
      y_pe(ype),
      widths(w) {
  if (!fitsUnsigned(ype, w.ype)) {
    std::ostringstream s;
    s << this->name() << ": Y_pe " << ype << " does not fit its " << w.ype << "-bit register";
    SC_REPORT_ERROR("vr/width", s.str().c_str());
  }
  SC_METHOD(clock);
  sensitive << clk.pos();
  dont_initialize();
  SC_METHOD(compare);
  sensitive << v;
}

void WarpPe::clock() {
  const WarpVoxel next = warpPeStep(in_below.read(), sel_below.read(), in_straight.read(),
                                    sel_straight.read(), in_above.read(), sel_above.read(), drop);
  dropped += uint64_t(drop);
  if (next.valid && !fitsSigned(next.vy, widths.vy)) {
    std::ostringstream s;
    s << name() << ": V_y " << next.vy << " does not fit its " << widths.vy << "-bit register at "
      << sc_time_stamp();
    SC_REPORT_ERROR("vr/width", s.str().c_str());
  }
  v.write(next);
}

void WarpPe::compare() { cmp.write(warpCompare(v.read(), y_pe)); }

void WarpPe::start_of_simulation() {
  if (!tf_) return;
  const std::string p = std::string(name()) + ".";
  sc_trace(tf_, y_pe, p + "y_pe", widths.ype);
  traceWarpVoxel(tf_, in_below.read(), p + "in_below.", widths);
  traceWarpCompare(tf_, sel_below.read(), p + "sel_below.");
  traceWarpVoxel(tf_, in_straight.read(), p + "in_straight.", widths);
  traceWarpCompare(tf_, sel_straight.read(), p + "sel_straight.");
  traceWarpVoxel(tf_, in_above.read(), p + "in_above.", widths);
  traceWarpCompare(tf_, sel_above.read(), p + "sel_above.");
  traceWarpVoxel(tf_, v.read(), p, widths);
  traceWarpCompare(tf_, cmp.read(), p);
  sc_trace(tf_, drop, p + "drop", 2);
}

}  // namespace vr
