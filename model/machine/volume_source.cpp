// The host's writes.
#include "model/machine/volume_source.h"

#include <cstring>

#include "model/machine/double_buffered_memory.h"

namespace vr::machine {

using namespace sc_core;

VolumeSource::VolumeSource(const sc_module_name& name, const std::vector<FrameRequest>& frames,
                           const DoubleBufferedMemory& memory)
    : sc_module(name), socket("socket"), frames_(frames), memory_(memory) {
  SC_METHOD(step);
}

bool VolumeSource::transport(tlm::tlm_command cmd, uint64_t address, uint8_t* data, unsigned length,
                             sc_time& delay) {
  tlm::tlm_generic_payload trans;
  trans.set_command(cmd);
  trans.set_address(address);
  trans.set_data_ptr(data);
  trans.set_data_length(length);
  trans.set_streaming_width(length);
  trans.set_byte_enable_ptr(nullptr);
  trans.set_dmi_allowed(false);
  trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  socket->b_transport(trans, delay);
  ++transactions;
  if (trans.is_response_error()) {
    SC_REPORT_ERROR("vr/machine",
                    ("memory refused a transaction: " + trans.get_response_string()).c_str());
    return false;
  }
  return true;
}

void VolumeSource::step() {
  if (frame_ >= frames_.size()) return;  // every volume written: no more triggers
  const Volume& v = *frames_[frame_].volume;
  sc_time delay = SC_ZERO_TIME;
  if (!writing_) {
    // A free buffer? Then the volume's dims, the view's swap, begin.
    uint32_t status = 0;
    if (!transport(tlm::TLM_READ_COMMAND, kMemCtrlStatus, reinterpret_cast<uint8_t*>(&status), 4,
                   delay))
      return;
    if (!(status & 1u)) {
      next_trigger(memory_.bufferFreed());
      return;
    }
    uint32_t dims[3] = {uint32_t(v.nx), uint32_t(v.ny), uint32_t(v.nz)};
    uint32_t swap = packSwap(frames_[frame_].view.swap), begin = 1;
    if (!transport(tlm::TLM_WRITE_COMMAND, kMemCtrlDims, reinterpret_cast<uint8_t*>(dims), 12,
                   delay) ||
        !transport(tlm::TLM_WRITE_COMMAND, kMemCtrlSwap, reinterpret_cast<uint8_t*>(&swap), 4,
                   delay) ||
        !transport(tlm::TLM_WRITE_COMMAND, kMemCtrlBegin, reinterpret_cast<uint8_t*>(&begin), 4,
                   delay))
      return;
    writing_ = true;
    offset_ = 0;
  }
  // One world row of voxels.
  const size_t row = size_t(v.nx);
  if (!transport(tlm::TLM_WRITE_COMMAND, kMemData + offset_,
                 const_cast<uint8_t*>(&v.voxels[offset_]), unsigned(row), delay))
    return;
  offset_ += row;
  if (offset_ >= v.voxels.size()) {
    writing_ = false;
    ++frame_;
  }
  next_trigger(delay);
}

}  // namespace vr::machine
