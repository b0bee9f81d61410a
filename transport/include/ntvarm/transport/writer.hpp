#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/qos.hpp"
#include "ntvarm/transport/sample.hpp"
#include "ntvarm/transport/topic.hpp"

namespace ntvarm::transport {

// The type-independent part of a Writer. Each writer has its own publisher (carrying the partitions).
class WriterBase {
 public:
  WriterBase(const Participant& participant, const detail::HandlePtr& topic, std::string topic_name,
             const QosProfile& qos);
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;
  WriterBase(WriterBase&&) noexcept = default;
  WriterBase& operator=(WriterBase&&) noexcept = default;

  // Readers currently matched (discovered, compatible QoS and partition). A count, which any observer
  // raises: to wait for a peer, wait for its reader by name (matched_reader_participants, node::PeerMatches).
  std::int32_t matched_readers() const;
  // The participants (GUIDs, as ParticipantMonitor reports them) of the readers matched now, so a writer can
  // wait for the reader of a named peer rather than for a count any observer satisfies.
  std::vector<std::array<std::uint8_t, 16>> matched_reader_participants() const;
  // Blocks until every matched reliable reader acknowledged everything written (so a process can exit without
  // losing its last samples); false on timeout.
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) const;
  const std::string& topic_name() const noexcept { return topic_name_; }
  // Samples DDS accepted from this writer. A node reports it per topic in its summary, so a run can compare
  // what was published on a reliable keep-all topic with what a reader (the recorder) got.
  std::uint64_t written() const noexcept { return written_; }
  // Samples try_write() could not write, and why the last one failed ("" if none did).
  std::uint64_t failed() const noexcept { return failed_; }
  std::string last_failure() const;

 protected:
  ~WriterBase() = default;
  void write_untyped(const void* sample) const;
  bool try_write_untyped(const void* sample) const;

 private:
  std::string topic_name_;
  detail::HandlePtr writer_;
  mutable std::uint64_t written_ = 0;  // write() is const (DDS keeps the state); a writer has one thread
  mutable std::uint64_t failed_ = 0;
  mutable std::int32_t last_failure_ = 0;  // a dds_return_t
};

// Publishes T on a topic. write() throws DdsError when DDS refuses the sample (e.g. a sequence longer than
// its bound, or a reliable keep-all history that stays full past max_blocking_time). Move-only.
template <msg::Message T>
class Writer : public WriterBase {
 public:
  Writer(const Participant& participant, const Topic<T>& topic,
         const QosProfile& qos = QosProfile::reliable())
      : WriterBase(participant, topic.handle(), topic.name(), qos) {}

  void write(const T& sample) const { write_untyped(&sample); }
  void write(const Sample<T>& sample) const { write_untyped(&sample.get()); }
  // As write(), but a refusal is counted (failed()) and returned as false rather than thrown: for a node
  // that must outlive a reader that lags or died (a reliable writer blocks up to its max_blocking_time while
  // a reader's history is full, and then fails).
  bool try_write(const Sample<T>& sample) const { return try_write_untyped(&sample.get()); }
};

}  // namespace ntvarm::transport
