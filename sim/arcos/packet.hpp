#pragma once
/// ARCOS packets (the Pioneer's serial/TCP protocol, as ARIA and MobileSim speak it):
/// 0xFA 0xFB, a count byte (the bytes after it, the 2-byte checksum included), the payload
/// (command or packet-type byte, then data) and a 16-bit checksum sent high byte first. The
/// checksum sums the payload as big-endian byte pairs (mod 2^16) and XORs an odd last byte into
/// the low byte. Command arguments: 0x3B and a little-endian 16-bit value for an int >= 0, 0x1B
/// and the absolute value for an int < 0, 0x2B, a length byte and the characters for a string.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace twistbench::arcos {

inline constexpr std::uint8_t kHeader0 = 0xFA;
inline constexpr std::uint8_t kHeader1 = 0xFB;
inline constexpr std::uint8_t kArgInt = 0x3B;     ///< positive int argument
inline constexpr std::uint8_t kArgNegInt = 0x1B;  ///< negative int, sent as |value|
inline constexpr std::uint8_t kArgString = 0x2B;  ///< length-prefixed string argument
/// Smallest and largest count byte: a payload byte and the checksum; a whole packet of 255.
inline constexpr std::size_t kMinCount = 3;
inline constexpr std::size_t kMaxCount = 252;
/// Largest payload (command byte and data) that fits in one packet.
inline constexpr std::size_t kMaxPayload = kMaxCount - 2;

using Bytes = std::vector<std::uint8_t>;

/// The checksum of a payload (from the command byte to the last data byte).
std::uint16_t Checksum(std::span<const std::uint8_t> payload);

/// The whole packet around `payload` (1 .. kMaxPayload bytes; longer payloads are truncated).
Bytes EncodePacket(std::span<const std::uint8_t> payload);

/// A command without an argument (SYNC0/1/2, PULSE, OPEN, CLOSE, STOP, ...).
Bytes EncodeCommand(std::uint8_t command);
/// A command with an int argument, clamped to [-32767, 32767].
Bytes EncodeIntCommand(std::uint8_t command, int value);
/// A command with a string argument (at most 200 characters are sent).
Bytes EncodeStringCommand(std::uint8_t command, const std::string& text);

/// A client command read back from its payload.
struct Command {
  enum class Arg { kNone, kInt, kString, kMalformed };
  std::uint8_t number = 0;  ///< the command byte
  Arg arg = Arg::kNone;
  int value = 0;     ///< kInt: the signed argument
  std::string text;  ///< kString: the argument
};

/// Parses a command payload (nullopt when empty).
std::optional<Command> DecodeCommand(std::span<const std::uint8_t> payload);

/// What a PacketReceiver has thrown away.
struct ReceiverStats {
  long packets = 0;        ///< good packets delivered
  long bad_checksums = 0;  ///< a complete packet whose checksum did not match
  long bad_counts = 0;     ///< a header followed by a count outside [kMinCount, kMaxCount]
  long truncated = 0;      ///< a packet cut short by the next header (or by Reset())
  long skipped_bytes = 0;  ///< bytes outside any packet, discarded while seeking a header
};

/// Reassembles packets from a byte stream (any chunking). Never gives up on a stream: after a
/// bad packet it drops the header's first byte and looks for the next header, so a good packet
/// after any garbage is found. Memory is bounded by one packet plus the latest chunk.
class PacketReceiver {
 public:
  /// Appends received bytes.
  void Feed(std::span<const std::uint8_t> bytes);
  /// The next good packet's payload, or nullopt when no complete packet is buffered.
  std::optional<Bytes> Next();
  /// Discards buffered bytes (a partial packet counts as truncated).
  void Reset();

  const ReceiverStats& stats() const { return stats_; }

 private:
  Bytes buffer_;
  std::size_t start_ = 0;  // first unread byte of buffer_
  ReceiverStats stats_;
};

/// Little-endian field writers and a bounds-checked reader for packet data.
void PutU8(Bytes& out, int value);
void PutU16(Bytes& out, int value);  ///< low 16 bits of value, little-endian
class DataReader {
 public:
  explicit DataReader(std::span<const std::uint8_t> data) : data_(data) {}
  /// nullopt once the data is exhausted
  std::optional<int> U8();
  std::optional<int> U16();
  std::optional<int> S16();
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
};

}  // namespace twistbench::arcos
