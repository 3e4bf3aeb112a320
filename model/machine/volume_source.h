// The host or acquisition device: writes each frame's volume into the double-buffered
// memory through TLM-2.0 (simple_initiator_socket, blocking transport), one world row of
// voxels a transaction, the next one when the delay the memory annotates has passed. It
// starts the next volume as soon as the memory has a free buffer (CTRL_STATUS, and the
// memory's buffer-freed interrupt), so volume k + 1 is written while frame k renders. An
// SC_METHOD with next_trigger, not a thread: no transaction waits.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <systemc>
#include <tlm>
#include <vector>

#include "model/machine/frame_context.h"

namespace vr::machine {

class DoubleBufferedMemory;

class VolumeSource : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<VolumeSource> socket;

  SC_HAS_PROCESS(VolumeSource);
  VolumeSource(const sc_core::sc_module_name& name, const std::vector<FrameRequest>& frames,
               const DoubleBufferedMemory& memory);

  uint64_t transactions = 0;

 private:
  void step();  // SC_METHOD: one transaction (or a wait for a free buffer)
  bool transport(tlm::tlm_command cmd, uint64_t address, uint8_t* data, unsigned length,
                 sc_core::sc_time& delay);
  const std::vector<FrameRequest>& frames_;
  const DoubleBufferedMemory& memory_;
  size_t frame_ = 0, offset_ = 0;
  bool writing_ = false;
};

}  // namespace vr::machine
