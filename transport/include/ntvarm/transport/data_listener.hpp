#pragma once

#include <functional>

#include "ntvarm/transport/reader.hpp"

namespace ntvarm::transport {

// A reader's data listener (ReaderBase::set_data_listener) for as long as this object lives. Declared after
// everything its callback uses, it removes the callback (waiting for a call in progress) before any of those
// is destroyed, on every way out, a failed run's exception included: a reader declared before them would
// otherwise keep calling into destroyed members until its own destructor. The reader must outlive it and
// stay where it is (not be moved from). Move-only; empty by default.
class DataListener {
 public:
  DataListener() = default;
  DataListener(ReaderBase& reader, std::function<void()> callback);
  DataListener(const DataListener&) = delete;
  DataListener& operator=(const DataListener&) = delete;
  DataListener(DataListener&& other) noexcept;
  DataListener& operator=(DataListener&& other) noexcept;
  ~DataListener();

  // Removes the callback now; returns once a call in progress has finished.
  void reset() noexcept;
  bool active() const noexcept { return reader_ != nullptr; }

 private:
  ReaderBase* reader_ = nullptr;
};

}  // namespace ntvarm::transport
