#pragma once
// The messages of a recording in log-time order, read on a background thread ahead of their use, so that
// loading and decompressing the next chunk (a millisecond or more for a chunk of a second of 1 kHz traffic on
// a loaded machine) never delays a message that is due. The thread runs under normal scheduling even when the
// player is real-time, and stays at most `max_bytes` of message data ahead.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "ntvarm/mcap/reader.hpp"

namespace ntvarm::recorder {

class ReadAhead {
 public:
  struct Message {
    std::uint16_t channel_id = 0;
    mcap::MessageHeader header;
    std::vector<std::uint8_t> data;
  };

  // `reader` must outlive this object and is not to be used elsewhere until it is destroyed.
  ReadAhead(mcap::Reader& reader, mcap::ReadFilter filter, std::size_t max_bytes = 16u << 20);
  ~ReadAhead();
  ReadAhead(const ReadAhead&) = delete;
  ReadAhead& operator=(const ReadAhead&) = delete;

  // Blocks until `bytes` of message data (at most max_bytes) are read ahead, or the whole file is.
  void wait_until_filled(std::size_t bytes);
  // The next message, waiting for the thread if needed; nullopt after the last one. Rethrows what the
  // reading thread threw.
  std::optional<Message> next();

 private:
  void run(mcap::Reader& reader, const mcap::ReadFilter& filter);

  const std::size_t max_bytes_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Message> queue_;
  std::size_t queued_bytes_ = 0;
  bool done_ = false;       // the thread read everything (or failed)
  bool cancelled_ = false;  // the consumer is gone
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace ntvarm::recorder
