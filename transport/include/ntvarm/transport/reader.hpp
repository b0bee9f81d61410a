#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/qos.hpp"
#include "ntvarm/transport/sample.hpp"
#include "ntvarm/transport/serialized_sample.hpp"
#include "ntvarm/transport/topic.hpp"

namespace ntvarm::transport {

class WaitSet;

// The type-independent part of a Reader. Each reader has its own subscriber (carrying the partitions) and a
// condition, used by WaitSet, that is triggered while the reader holds samples not yet read or taken.
class ReaderBase {
 public:
  ReaderBase(const Participant& participant, const detail::HandlePtr& topic, std::string topic_name,
             const QosProfile& qos);
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;
  ReaderBase(ReaderBase&&) noexcept = default;
  ReaderBase& operator=(ReaderBase&&) noexcept = default;

  // Writers currently matched (discovered, compatible QoS and partition). A count (see
  // WriterBase::matched_readers): to wait for a peer, wait for its writer by name.
  std::int32_t matched_writers() const;
  // The participant GUIDs of the matched writers, so a node can tell whose writers it has matched (the
  // counterpart of WriterBase::matched_reader_participants).
  std::vector<std::array<std::uint8_t, 16>> matched_writer_participants() const;
  // Takes up to max samples as their serialized CDR (with the 4-byte encapsulation header), for a recorder.
  std::vector<SerializedSample> take_serialized(std::size_t max = 256) const;
  // The same into `out` (resized to the count taken, which it returns): its samples' byte buffers are reused,
  // so a recorder taking in a loop allocates only when a sample outgrows the one it replaces.
  std::size_t take_serialized(std::vector<SerializedSample>& out, std::size_t max) const;
  const std::string& topic_name() const noexcept { return topic_name_; }
  // Calls `callback` from DDS's receive thread as samples arrive (a data-available listener), so that a node
  // can pass them on without waking its own thread; an empty function removes it, waiting for a call in
  // progress. The callback runs concurrently with the node's thread: it must lock what it shares with it,
  // and must not block. It is removed when this object goes (other handles may keep the DDS reader).
  void set_data_listener(std::function<void()> callback);

 protected:
  ~ReaderBase();
  // Reads or takes into the caller's zeroed (or previously filled) samples; returns the count.
  std::size_t fetch(void** samples, SampleInfo* infos, std::size_t max, bool take) const;

 private:
  friend class WaitSet;
  std::string topic_name_;
  std::unique_ptr<std::function<void()>> listener_;  // the data listener's function, while one is set
  detail::HandlePtr reader_;
  detail::HandlePtr unread_condition_;
};

// Receives T from a topic. take() removes samples from the reader, read() leaves them (marked read). Both
// return at most `max` samples, oldest first per instance, including invalid ones (info.valid_data == false)
// that only report an instance state change. Move-only.
template <msg::Message T>
class Reader : public ReaderBase {
 public:
  static constexpr std::size_t kDefaultBatch = 256;

  Reader(const Participant& participant, const Topic<T>& topic,
         const QosProfile& qos = QosProfile::reliable())
      : ReaderBase(participant, topic.handle(), topic.name(), qos) {}

  std::vector<Received<T>> take(std::size_t max = kDefaultBatch) { return fetch_all(max, true); }
  std::vector<Received<T>> read(std::size_t max = kDefaultBatch) { return fetch_all(max, false); }

  // Takes up to max samples and calls fn(const T&, const SampleInfo&) for each one with valid data; returns
  // how many it called fn for.
  template <class Fn>
  std::size_t take_each(Fn&& fn, std::size_t max = kDefaultBatch) {
    return take_each_in_place(
        [&](Sample<T>& sample, const SampleInfo& info) { fn(std::as_const(sample.get()), info); }, max);
  }

  // take_each with each sample given as the reader's own buffer slot, fn(Sample<T>&, const SampleInfo&):
  // fn may move the contents out or swap them with a sample of its own instead of copying them. What it
  // leaves in the slot is overwritten by the next take, which fills sequence buffers it finds there in place
  // when they are large enough (a swapped-in sample of the same sizes costs no allocation either).
  template <class Fn>
  std::size_t take_each_in_place(Fn&& fn, std::size_t max = kDefaultBatch) {
    const std::size_t n = fetch_into_buffer(max, true);
    std::size_t valid = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!infos_[i].valid_data) continue;
      fn(buffer_[i], std::as_const(infos_[i]));
      ++valid;
    }
    return valid;
  }

 private:
  std::size_t fetch_into_buffer(std::size_t max, bool take) {
    if (buffer_.size() < max) {
      buffer_.resize(max);
      infos_.resize(max);
      pointers_.resize(max);
    }
    for (std::size_t i = 0; i < max; ++i) pointers_[i] = &buffer_[i].get();
    return fetch(pointers_.data(), infos_.data(), max, take);
  }

  std::vector<Received<T>> fetch_all(std::size_t max, bool take) {
    const std::size_t n = fetch_into_buffer(max, take);
    std::vector<Received<T>> out;
    out.reserve(n);
    // Moving leaves the buffer slot zeroed, ready for the next fetch.
    for (std::size_t i = 0; i < n; ++i) out.push_back(Received<T>{std::move(buffer_[i]), infos_[i]});
    return out;
  }

  // Reused between calls; sequence buffers DDS allocated in a slot stay there for the next fetch.
  std::vector<Sample<T>> buffer_;
  std::vector<SampleInfo> infos_;
  std::vector<void*> pointers_;
};

}  // namespace ntvarm::transport
