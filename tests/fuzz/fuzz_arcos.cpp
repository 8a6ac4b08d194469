// Fuzz target: the ARCOS packet decoder and the firmware behind it. The bytes arrive as a
// client's stream in chunks whose sizes the input's own bytes choose; every packet found is
// decoded as a command and handed to the firmware (handshake, motion commands, SETA/SETV...),
// and as a SIP, and the firmware runs a cycle after each chunk.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "sim/arcos/firmware.hpp"
#include "sim/arcos/packet.hpp"
#include "sim/arcos/sip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace twistbench::arcos;
  PacketReceiver receiver;
  Firmware firmware(FirmwareConfig{});
  double t = 0.0;
  std::size_t at = 0;
  while (at < size) {
    const std::size_t chunk = std::min<std::size_t>(1 + data[at] % 64, size - at);
    receiver.Feed(std::span<const std::uint8_t>(data + at, chunk));
    at += chunk;
    while (auto payload = receiver.Next()) {
      (void)DecodeCommand(*payload);
      (void)ParseSipPayload(*payload);
      (void)firmware.Handle(*payload, t, 0.0);
    }
    t += 0.005;
    (void)firmware.Update(t, 0.005, 0.0);
    (void)firmware.Wheels();
  }
  return 0;
}
