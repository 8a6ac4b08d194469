#include "sim/arcos/packet.hpp"

#include <algorithm>
#include <cstdlib>

namespace twistbench::arcos {

std::uint16_t Checksum(std::span<const std::uint8_t> payload) {
  unsigned sum = 0;
  std::size_t i = 0;
  // big-endian pairs, mod 2^16
  for (; i + 1 < payload.size(); i += 2) {
    sum = (sum + ((static_cast<unsigned>(payload[i]) << 8) | payload[i + 1])) & 0xFFFFu;
  }
  // an odd last byte goes into the low byte
  if (i < payload.size()) sum ^= payload[i];
  return static_cast<std::uint16_t>(sum);
}

Bytes EncodePacket(std::span<const std::uint8_t> payload) {
  const std::span<const std::uint8_t> body = payload.first(std::min(payload.size(), kMaxPayload));
  Bytes out;
  out.reserve(body.size() + 5);
  out.push_back(kHeader0);
  out.push_back(kHeader1);
  out.push_back(static_cast<std::uint8_t>(body.size() + 2));
  out.insert(out.end(), body.begin(), body.end());
  const std::uint16_t sum = Checksum(body);
  out.push_back(static_cast<std::uint8_t>(sum >> 8));
  out.push_back(static_cast<std::uint8_t>(sum & 0xFF));
  return out;
}

Bytes EncodeCommand(std::uint8_t command) {
  const std::uint8_t payload[] = {command};
  return EncodePacket(payload);
}

Bytes EncodeIntCommand(std::uint8_t command, int value) {
  const int clamped = std::clamp(value, -32767, 32767);
  const int magnitude = std::abs(clamped);
  const std::uint8_t payload[] = {command, clamped < 0 ? kArgNegInt : kArgInt,
                                  static_cast<std::uint8_t>(magnitude & 0xFF),
                                  static_cast<std::uint8_t>((magnitude >> 8) & 0xFF)};
  return EncodePacket(payload);
}

Bytes EncodeStringCommand(std::uint8_t command, const std::string& text) {
  const std::size_t n = std::min<std::size_t>(text.size(), 200);
  Bytes payload = {command, kArgString, static_cast<std::uint8_t>(n)};
  payload.insert(payload.end(), text.begin(), text.begin() + static_cast<std::ptrdiff_t>(n));
  return EncodePacket(payload);
}

std::optional<Command> DecodeCommand(std::span<const std::uint8_t> payload) {
  if (payload.empty()) return std::nullopt;
  Command c;
  c.number = payload[0];
  if (payload.size() == 1) return c;
  const std::uint8_t type = payload[1];
  if ((type == kArgInt || type == kArgNegInt) && payload.size() >= 4) {
    const int magnitude = payload[2] | (payload[3] << 8);
    c.arg = Command::Arg::kInt;
    c.value = type == kArgNegInt ? -magnitude : magnitude;
  } else if (type == kArgString && payload.size() >= 3 &&
             payload.size() >= 3u + static_cast<std::size_t>(payload[2])) {
    c.arg = Command::Arg::kString;
    c.text.assign(payload.begin() + 3, payload.begin() + 3 + payload[2]);
  } else {
    c.arg = Command::Arg::kMalformed;
  }
  return c;
}

void PacketReceiver::Feed(std::span<const std::uint8_t> bytes) {
  // compact before growing, so the buffer holds at most one packet plus this chunk
  if (start_ > 0) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Bytes> PacketReceiver::Next() {
  while (true) {
    // seek a header
    std::size_t i = start_;
    while (i < buffer_.size() && buffer_[i] != kHeader0) ++i;
    stats_.skipped_bytes += static_cast<long>(i - start_);
    start_ = i;
    if (buffer_.size() - start_ < 3) return std::nullopt;
    if (buffer_[start_ + 1] != kHeader1) {
      ++stats_.skipped_bytes;
      ++start_;
      continue;
    }
    const std::size_t count = buffer_[start_ + 2];
    if (count < kMinCount || count > kMaxCount) {
      ++stats_.bad_counts;
      ++start_;
      continue;
    }
    if (buffer_.size() - start_ < 3 + count) return std::nullopt;
    const std::span<const std::uint8_t> payload(buffer_.data() + start_ + 3, count - 2);
    const std::uint16_t sent = static_cast<std::uint16_t>((buffer_[start_ + 1 + count] << 8) |
                                                          buffer_[start_ + 2 + count]);
    if (Checksum(payload) != sent) {
      // a header inside the span means this packet was cut short and the next one began
      bool cut = false;
      for (std::size_t j = start_ + 3; j + 1 < start_ + 3 + count; ++j) {
        if (buffer_[j] == kHeader0 && buffer_[j + 1] == kHeader1) cut = true;
      }
      ++(cut ? stats_.truncated : stats_.bad_checksums);
      ++start_;
      continue;
    }
    Bytes out(payload.begin(), payload.end());
    start_ += 3 + count;
    ++stats_.packets;
    return out;
  }
}

void PacketReceiver::Reset() {
  if (start_ < buffer_.size()) {
    if (buffer_[start_] == kHeader0) {
      ++stats_.truncated;
    } else {
      stats_.skipped_bytes += static_cast<long>(buffer_.size() - start_);
    }
  }
  buffer_.clear();
  start_ = 0;
}

void PutU8(Bytes& out, int value) { out.push_back(static_cast<std::uint8_t>(value & 0xFF)); }

void PutU16(Bytes& out, int value) {
  out.push_back(static_cast<std::uint8_t>(value & 0xFF));
  out.push_back(static_cast<std::uint8_t>((value >> 8) & 0xFF));
}

std::optional<int> DataReader::U8() {
  if (pos_ >= data_.size()) return std::nullopt;
  return data_[pos_++];
}

std::optional<int> DataReader::U16() {
  if (pos_ + 2 > data_.size()) return std::nullopt;
  const int v = data_[pos_] | (data_[pos_ + 1] << 8);
  pos_ += 2;
  return v;
}

std::optional<int> DataReader::S16() {
  const auto v = U16();
  if (!v) return std::nullopt;
  return *v >= 0x8000 ? *v - 0x10000 : *v;
}

}  // namespace twistbench::arcos
