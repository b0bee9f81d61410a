#pragma once

#include <utility>

#include "ntvarm/msg/messages.hpp"
#include "ntvarm/transport/sample_info.hpp"

namespace ntvarm::transport {

namespace detail {
// Frees the heap members (sequence buffers with _release set) of a sample, leaving it zeroed.
void free_sample_contents(void* sample, const dds_topic_descriptor_t& descriptor) noexcept;
// Deep copy of src into dst (whose contents are freed first).
void copy_sample(void* dst, const void* src, const dds_topic_descriptor_t& descriptor);
}  // namespace detail

// Owns one message value: the generated C struct plus the heap buffers of its sequences, which it frees.
// Copies are deep; moves steal the buffers.
template <msg::Message T>
class Sample {
 public:
  Sample() noexcept : value_{} {}
  explicit Sample(const T& value) : value_{} { detail::copy_sample(&value_, &value, descriptor()); }
  Sample(const Sample& other) : value_{} { detail::copy_sample(&value_, &other.value_, descriptor()); }
  Sample(Sample&& other) noexcept : value_(std::exchange(other.value_, T{})) {}
  Sample& operator=(const Sample& other) {
    if (this != &other) detail::copy_sample(&value_, &other.value_, descriptor());
    return *this;
  }
  Sample& operator=(Sample&& other) noexcept {
    if (this != &other) {
      detail::free_sample_contents(&value_, descriptor());
      value_ = std::exchange(other.value_, T{});
    }
    return *this;
  }
  ~Sample() { detail::free_sample_contents(&value_, descriptor()); }

  T& get() noexcept { return value_; }
  const T& get() const noexcept { return value_; }
  T& operator*() noexcept { return value_; }
  const T& operator*() const noexcept { return value_; }
  T* operator->() noexcept { return &value_; }
  const T* operator->() const noexcept { return &value_; }

 private:
  static const dds_topic_descriptor_t& descriptor() { return msg::MessageTraits<T>::descriptor(); }
  T value_;
};

// A sample as read from a Reader.
template <msg::Message T>
struct Received {
  Sample<T> data;
  SampleInfo info;
};

}  // namespace ntvarm::transport
