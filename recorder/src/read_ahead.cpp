#include "read_ahead.hpp"

#include <sched.h>

#include <algorithm>

namespace ntvarm::recorder {

namespace {
// Thrown from the reader's callback to end the iteration early when the consumer is gone.
struct Cancelled {};
}  // namespace

ReadAhead::ReadAhead(mcap::Reader& reader, mcap::ReadFilter filter, std::size_t max_bytes)
    : max_bytes_(max_bytes), thread_([this, &reader, f = std::move(filter)] { run(reader, f); }) {}

ReadAhead::~ReadAhead() {
  {
    std::lock_guard lock(mutex_);
    cancelled_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void ReadAhead::run(mcap::Reader& reader, const mcap::ReadFilter& filter) {
  // A real-time player's threads inherit its SCHED_FIFO priority: one below it, so publishing preempts
  // reading ahead while reading still runs before every normal process.
  sched_param param{};
  const int policy = sched_getscheduler(0);
  if ((policy == SCHED_FIFO || policy == SCHED_RR) && sched_getparam(0, &param) == 0 &&
      param.sched_priority > sched_get_priority_min(policy)) {
    --param.sched_priority;
    sched_setscheduler(0, policy, &param);
  }
  try {
    reader.for_each_message(filter, mcap::ReadOrder::kLogTime, [&](const mcap::MessageView& m) {
      Message item{m.channel.id, m.header, std::vector<std::uint8_t>(m.data.begin(), m.data.end())};
      std::unique_lock lock(mutex_);
      // Always accept one message, so one larger than max_bytes still gets through.
      changed_.wait(lock, [&] { return cancelled_ || queue_.empty() || queued_bytes_ < max_bytes_; });
      if (cancelled_) throw Cancelled{};
      queued_bytes_ += item.data.size();
      queue_.push_back(std::move(item));
      lock.unlock();
      changed_.notify_all();
    });
  } catch (const Cancelled&) {
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
  }
  {
    std::lock_guard lock(mutex_);
    done_ = true;
  }
  changed_.notify_all();
}

void ReadAhead::wait_until_filled(std::size_t bytes) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return done_ || queued_bytes_ >= std::min(bytes, max_bytes_); });
}

std::optional<ReadAhead::Message> ReadAhead::next() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !queue_.empty() || done_; });
  if (queue_.empty()) {
    if (error_) std::rethrow_exception(error_);
    return std::nullopt;
  }
  Message m = std::move(queue_.front());
  queue_.pop_front();
  queued_bytes_ -= m.data.size();
  lock.unlock();
  changed_.notify_all();
  return m;
}

}  // namespace ntvarm::recorder
