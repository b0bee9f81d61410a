#include "ntvarm/transport/writer.hpp"

#include <dds/dds.h>

#include "dds_qos.hpp"
#include "matched_participants.hpp"
#include "ntvarm/transport/error.hpp"

namespace ntvarm::transport {

WriterBase::WriterBase(const Participant& participant, const detail::HandlePtr& topic, std::string topic_name,
                       const QosProfile& qos)
    : topic_name_(std::move(topic_name)) {
  const detail::QosPtr endpoint = detail::endpoint_qos(qos);
  const detail::QosPtr group = detail::group_qos(participant.in_run(qos));
  const detail::HandlePtr publisher =
      detail::adopt(dds_create_publisher(participant.handle()->entity(), group.get(), nullptr),
                    "create_publisher for '" + topic_name_ + "'", {participant.handle()});
  writer_ = detail::adopt(dds_create_writer(publisher->entity(), topic->entity(), endpoint.get(), nullptr),
                          "create_writer for '" + topic_name_ + "'", {publisher, topic});
}

void WriterBase::write_untyped(const void* sample) const {
  const dds_return_t rc = dds_write(writer_->entity(), sample);
  if (rc < 0) check_return(rc, "write on '" + topic_name_ + "'");  // the message is built only on failure
  ++written_;
}

bool WriterBase::try_write_untyped(const void* sample) const {
  const dds_return_t rc = dds_write(writer_->entity(), sample);
  if (rc < 0) {
    ++failed_;
    last_failure_ = rc;
    return false;
  }
  ++written_;
  return true;
}

std::string WriterBase::last_failure() const {
  return failed_ == 0 ? std::string() : std::string(dds_strretcode(last_failure_));
}

std::int32_t WriterBase::matched_readers() const {
  dds_publication_matched_status_t status{};
  check_return(dds_get_publication_matched_status(writer_->entity(), &status),
               "get_publication_matched_status on '" + topic_name_ + "'");
  return static_cast<std::int32_t>(status.current_count);
}

std::vector<std::array<std::uint8_t, 16>> WriterBase::matched_reader_participants() const {
  return detail::matched_participants(writer_->entity(), dds_get_matched_subscriptions,
                                      dds_get_matched_subscription_data, "get_matched_subscriptions",
                                      topic_name_);
}

bool WriterBase::wait_for_acknowledgments(std::chrono::nanoseconds timeout) const {
  const dds_return_t rc = dds_wait_for_acks(writer_->entity(), timeout.count() < 0 ? 0 : timeout.count());
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  check_return(rc, "wait_for_acks on '" + topic_name_ + "'");
  return true;
}

}  // namespace ntvarm::transport
