// An idempotent request to a node, re-sent until the node answers it: the request topic is volatile, so a
// copy written before the node's reader matched ours is lost to it; the node acts on the first copy of a
// request id and answers every copy (in a status sample that names the id it answers). Read the answers
// with a volatile reader where the node keeps a history of statuses for late readers
// (QosProfile::status_log): a kept status that answered an earlier copy of the same id is not this copy's
// answer.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>

#include "ntvarm/transport/transport.hpp"

namespace ntvarm::cli {

/// A request id from the realtime clock (ns): unique across the invocations of a verb.
std::uint64_t fresh_request_id();

template <class Request, class Answer>
class RequestClient {
 public:
  using Clock = std::chrono::steady_clock;

  RequestClient(transport::Participant& participant, const transport::QosProfile& answer_qos,
                std::chrono::milliseconds resend_every = std::chrono::milliseconds(200))
      : request_topic_(participant),
        answer_topic_(participant),
        writer_(participant, request_topic_, transport::QosProfile::reliable()),
        reader_(participant, answer_topic_, answer_qos),
        waitset_(participant),
        resend_every_(resend_every) {
    waitset_.attach(reader_, 1);
  }

  /// Writes `request` now and every resend period until `answer_of` makes a result of an answer it takes
  /// (`answer_of(const Answer&) -> std::optional<R>`; empty: not this request's answer) or `deadline`
  /// passes (then empty).
  template <class AnswerOf>
  auto ask(const transport::Sample<Request>& request, Clock::time_point deadline, AnswerOf answer_of)
      -> decltype(answer_of(std::declval<const Answer&>())) {
    decltype(answer_of(std::declval<const Answer&>())) result;
    auto next_send = Clock::now();
    while (Clock::now() < deadline) {
      if (Clock::now() >= next_send) {
        writer_.write(request);
        next_send = Clock::now() + resend_every_;
      }
      reader_.take_each([&](const Answer& a, const transport::SampleInfo&) {
        if (!result) result = answer_of(a);
      });
      if (result) return result;
      waitset_.wait(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::min(deadline, next_send) - Clock::now()));
    }
    return result;
  }

 private:
  transport::Topic<Request> request_topic_;
  transport::Topic<Answer> answer_topic_;
  transport::Writer<Request> writer_;
  transport::Reader<Answer> reader_;
  transport::WaitSet waitset_;
  std::chrono::milliseconds resend_every_;
};

}  // namespace ntvarm::cli
