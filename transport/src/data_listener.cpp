#include "ntvarm/transport/data_listener.hpp"

#include <utility>

namespace ntvarm::transport {

DataListener::DataListener(ReaderBase& reader, std::function<void()> callback) {
  reader.set_data_listener(std::move(callback));
  reader_ = &reader;
}

DataListener::DataListener(DataListener&& other) noexcept : reader_(std::exchange(other.reader_, nullptr)) {}

DataListener& DataListener::operator=(DataListener&& other) noexcept {
  if (this != &other) {
    reset();
    reader_ = std::exchange(other.reader_, nullptr);
  }
  return *this;
}

DataListener::~DataListener() { reset(); }

void DataListener::reset() noexcept {
  ReaderBase* reader = std::exchange(reader_, nullptr);
  if (reader == nullptr) return;
  try {
    reader->set_data_listener({});
  } catch (...) {
    // Only a deleted DDS reader refuses, and a deleted reader calls nothing any more.
  }
}

}  // namespace ntvarm::transport
