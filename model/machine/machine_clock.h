// The machine's clocks: an sc_clock that, when nothing needs its level or its falling edge
// (no waveform, no per-PE modules, no process on negedge or value change), does not toggle:
// one timed wake-up a period notifies the rising edge, a delta later as sc_clock's own
// (so every clocked process runs in the same delta cycle either way). A shortcut of the
// simulator (model/arch/shortcuts.h): the edges, their times and order are sc_clock's.
#pragma once

#include <systemc>

#include "model/arch/shortcuts.h"

namespace vr::machine {

class MachineClock : public sc_core::sc_clock {
 public:
  MachineClock(const char* name, const sc_core::sc_time& period) : sc_clock(name, period) {}

  // The level will be read or traced: toggle it (decided when elaboration ends).
  void requireLevel() { level_ = true; }
  bool toggles() const { return !fast_; }
  // Without toggling: no rising edge until resumeAt (the machine is idle until then).
  void startParked() { parkRequested_ = true; }
  bool parked() const { return parked_; }
  // The rising edges resume from the first at or after now (this delta, if one is now);
  // the edges skipped since time 0 are counted.
  void resumeAt(const sc_core::sc_time& now) {
    if (!parked_) return;
    parked_ = false;
    const uint64_t p = period().value(), t = now.value(), k = (t + p - 1) / p;
    skipped_ = k;
    if (k * p == t)
      tick();
    else
      wake_.notify(sc_core::sc_time::from_value(k * p - t));
  }
  // Rising edges no process saw (parked).
  uint64_t edgesSkipped() const { return skipped_; }

  const sc_core::sc_event& posedge_event() const override { return rise_; }
  const sc_core::sc_event& negedge_event() const override {
    level_ = true;
    return sc_clock::negedge_event();
  }
  const sc_core::sc_event& value_changed_event() const override {
    level_ = true;
    return sc_clock::value_changed_event();
  }

 protected:
  void before_end_of_elaboration() override {
    fast_ = !level_ && simulatorShortcuts();
    if (!fast_) {
      sc_clock::before_end_of_elaboration();
      return;
    }
    sc_core::sc_spawn_options o;
    o.spawn_method();
    o.dont_initialize();
    o.set_sensitivity(&wake_);
    sc_core::sc_spawn([this] { tick(); }, sc_core::sc_gen_unique_name("tick"), &o);
    if (parkRequested_)
      parked_ = true;
    else
      wake_.notify(sc_core::SC_ZERO_TIME);  // the first rising edge at time 0, as sc_clock's
  }
  // The toggling clock: the rising edge's event in the delta its level rises.
  void update() override {
    const bool was = read();
    sc_clock::update();
    if (!was && read()) rise_.notify(sc_core::SC_ZERO_TIME);
  }

 private:
  void tick() {
    rise_.notify(sc_core::SC_ZERO_TIME);
    wake_.notify(period());
  }
  mutable bool level_ = false;
  bool fast_ = false, parkRequested_ = false, parked_ = false;
  uint64_t skipped_ = 0;
  sc_core::sc_event rise_, wake_;
};

}  // namespace vr::machine
