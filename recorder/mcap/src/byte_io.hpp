#pragma once
// Little-endian serialization helpers (internal). ByteReader checks every read against the bytes it was
// given and throws FormatError instead of reading past them.
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <stdexcept>
#include <string>

#include "ntvarm/mcap/records.hpp"

namespace ntvarm::mcap::detail {

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  explicit ByteWriter(Bytes& out) : out_(out) {}

  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void bytes32(std::span<const std::uint8_t> b) {
    u32(static_cast<std::uint32_t>(b.size()));
    raw(b);
  }
  void bytes64(std::span<const std::uint8_t> b) {
    u64(b.size());
    raw(b);
  }
  void string_map(const KeyValueMap& m) {
    const std::size_t at = begin_length32();
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
    end_length32(at);
  }
  void id_u64_map(const std::map<std::uint16_t, std::uint64_t>& m) {
    const std::size_t at = begin_length32();
    for (const auto& [k, v] : m) {
      u16(k);
      u64(v);
    }
    end_length32(at);
  }

  // Record framing: begin_record() writes the opcode and a placeholder length that end_record() patches.
  std::size_t begin_record(Opcode op) {
    u8(static_cast<std::uint8_t>(op));
    const std::size_t at = out_.size();
    u64(0);
    return at;
  }
  void end_record(std::size_t at) { patch(at, out_.size() - at - 8, 8); }

  std::size_t begin_length32() {
    const std::size_t at = out_.size();
    u32(0);
    return at;
  }
  void end_length32(std::size_t at) { patch(at, out_.size() - at - 4, 4); }

  std::size_t size() const { return out_.size(); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void patch(std::size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  Bytes& out_;
};

class ByteReader {
 public:
  ByteReader(std::span<const std::uint8_t> data, const char* what) : data_(data), what_(what) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::span<const std::uint8_t> raw(std::uint64_t n) {
    need(n);
    auto s = data_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::string str() {
    auto s = raw(u32());
    return std::string(s.begin(), s.end());
  }
  Bytes bytes32() {
    auto s = raw(u32());
    return Bytes(s.begin(), s.end());
  }
  std::span<const std::uint8_t> bytes64() { return raw(u64()); }
  KeyValueMap string_map() {
    ByteReader inner(raw(u32()), what_);
    KeyValueMap m;
    while (!inner.done()) {
      std::string k = inner.str();
      m[std::move(k)] = inner.str();
    }
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> id_u64_map() {
    ByteReader inner(raw(u32()), what_);
    std::map<std::uint16_t, std::uint64_t> m;
    while (!inner.done()) {
      const std::uint16_t k = inner.u16();
      m[k] = inner.u64();
    }
    return m;
  }

  bool done() const { return pos_ == data_.size(); }
  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }

 private:
  void need(std::uint64_t n) const {
    if (n > data_.size() - pos_) {
      throw FormatError(std::string(what_) + ": field of " + std::to_string(n) + " bytes at byte " +
                        std::to_string(pos_) + " runs past the end of the record (" +
                        std::to_string(data_.size()) + " bytes)");
    }
  }
  std::uint64_t le(int n) {
    need(static_cast<std::uint64_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(data_[pos_ + i]) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
  const char* what_;
};

inline std::uint64_t load_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace ntvarm::mcap::detail
