#pragma once
// Synthetic recordings for the MCAP tests: a few channels of pseudo-random CDR-like payloads.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "ntvarm/mcap/writer.hpp"

namespace ntvarm::mcap::testing {

struct Recording {
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Message> messages;  // in write order
};

inline Bytes random_bytes(std::mt19937& rng, std::size_t n) {
  Bytes b(n);
  // Compressible (a small alphabet) but not constant, like real samples.
  for (auto& x : b) x = static_cast<std::uint8_t>(rng() % 16);
  return b;
}

// Messages round-robin over the channels; log times increase by 1 ms with a per-channel jitter of up to
// 3 ms, so log-time order differs from write order.
inline Recording make_recording(std::size_t message_count, std::uint32_t seed,
                                std::size_t max_payload = 300) {
  std::mt19937 rng(seed);
  Recording r;
  const std::string idl = "module ntvarm { struct JointState { double q[6]; double qd[6]; }; };";
  r.schemas.push_back({1, "ntvarm::JointState", "omgidl", Bytes(idl.begin(), idl.end())});
  r.schemas.push_back({2, "ntvarm::Torque", "omgidl", random_bytes(rng, 50)});
  r.channels.push_back(
      {0, 1, "/arm/joint_state", "cdr", {{"reliability", "reliable"}, {"history", "keep_last 1"}}});
  r.channels.push_back({1, 2, "/arm/torque", "cdr", {{"reliability", "best_effort"}}});
  r.channels.push_back({2, 0, "/raw", "cdr", {}});
  for (std::size_t i = 0; i < message_count; ++i) {
    Message m;
    m.header.channel_id = static_cast<std::uint16_t>(i % r.channels.size());
    m.header.sequence = static_cast<std::uint32_t>(i);
    m.header.log_time = 1'000'000'000ull + i * 1'000'000ull + (rng() % 3'000'000ull);
    m.header.publish_time = m.header.log_time - (rng() % 100'000ull);
    m.data = random_bytes(rng, rng() % (max_payload + 1));
    r.messages.push_back(std::move(m));
  }
  return r;
}

inline void write_recording(Writer& w, const Recording& r) {
  for (const auto& s : r.schemas) w.add_schema(s.name, s.encoding, s.data);
  for (const auto& c : r.channels) w.add_channel(c.topic, c.schema_id, c.message_encoding, c.metadata);
  for (const auto& m : r.messages) {
    w.write(m.header.channel_id, m.header.sequence, m.header.log_time, m.header.publish_time, m.data);
  }
}

inline WriterOptions test_options(Compression c, std::uint64_t chunk_size) {
  WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk_size;
  o.max_chunk_duration = std::chrono::milliseconds(0);  // deterministic chunking by size only
  o.background_flush = false;
  o.sync = SyncPolicy::kNone;
  return o;
}

inline Bytes read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void write_file(const std::filesystem::path& p, std::span<const std::uint8_t> b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// A fresh directory per test under the system temp dir.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto d =
      std::filesystem::temp_directory_path() / ("ntvarm_mcap_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline bool same_message(const Message& a, const Message& b) {
  return a.header.channel_id == b.header.channel_id && a.header.sequence == b.header.sequence &&
         a.header.log_time == b.header.log_time && a.header.publish_time == b.header.publish_time &&
         a.data == b.data;
}

}  // namespace ntvarm::mcap::testing
