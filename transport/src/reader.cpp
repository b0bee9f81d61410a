#include "ntvarm/transport/reader.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include "dds_qos.hpp"
#include "matched_participants.hpp"
#include "ntvarm/transport/error.hpp"

namespace ntvarm::transport {

namespace {
SampleInfo convert(const dds_sample_info_t& info) {
  SampleInfo out;
  out.valid_data = info.valid_data;
  out.instance_alive = info.instance_state == DDS_IST_ALIVE;
  out.source_timestamp_ns = info.source_timestamp;
  out.publication_handle = info.publication_handle;
  out.instance_handle = info.instance_handle;
  return out;
}
}  // namespace

ReaderBase::ReaderBase(const Participant& participant, const detail::HandlePtr& topic, std::string topic_name,
                       const QosProfile& qos)
    : topic_name_(std::move(topic_name)) {
  const detail::QosPtr endpoint = detail::endpoint_qos(qos);
  const detail::QosPtr group = detail::group_qos(participant.in_run(qos));
  const detail::HandlePtr subscriber =
      detail::adopt(dds_create_subscriber(participant.handle()->entity(), group.get(), nullptr),
                    "create_subscriber for '" + topic_name_ + "'", {participant.handle()});
  reader_ = detail::adopt(dds_create_reader(subscriber->entity(), topic->entity(), endpoint.get(), nullptr),
                          "create_reader for '" + topic_name_ + "'", {subscriber, topic});
  unread_condition_ = detail::adopt(
      dds_create_readcondition(reader_->entity(),
                               DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE),
      "create_readcondition for '" + topic_name_ + "'", {reader_});
}

namespace {
void call_data_listener(dds_entity_t, void* arg) { (*static_cast<std::function<void()>*>(arg))(); }
}  // namespace

ReaderBase::~ReaderBase() {
  if (listener_ && reader_) dds_set_listener(reader_->entity(), nullptr);
}

void ReaderBase::set_data_listener(std::function<void()> callback) {
  if (!callback) {
    // Returns once a callback in progress has finished, so the function can go.
    check_return(dds_set_listener(reader_->entity(), nullptr), "set_listener on '" + topic_name_ + "'");
    listener_.reset();
    return;
  }
  auto function = std::make_unique<std::function<void()>>(std::move(callback));
  dds_listener_t* listener = dds_create_listener(function.get());
  dds_lset_data_available(listener, &call_data_listener);
  const dds_return_t rc = dds_set_listener(reader_->entity(), listener);
  dds_delete_listener(listener);  // the reader keeps its own copy
  check_return(rc, "set_listener on '" + topic_name_ + "'");
  listener_ = std::move(function);  // any earlier one is no longer called
}

std::size_t ReaderBase::fetch(void** samples, SampleInfo* infos, std::size_t max, bool take) const {
  if (max == 0) return 0;
  // Kept per thread: a take in a node's loop then allocates (and zeroes) nothing.
  thread_local std::vector<dds_sample_info_t> dds_infos;
  if (dds_infos.size() < max) dds_infos.resize(max);
  const auto n32 = static_cast<uint32_t>(max);
  const dds_return_t n = take ? dds_take(reader_->entity(), samples, dds_infos.data(), max, n32)
                              : dds_read(reader_->entity(), samples, dds_infos.data(), max, n32);
  if (n < 0)
    check_return(n, (take ? "take on '" : "read on '") + topic_name_ + "'");  // built on failure only
  for (dds_return_t i = 0; i < n; ++i) infos[i] = convert(dds_infos[static_cast<std::size_t>(i)]);
  return static_cast<std::size_t>(n);
}

std::vector<SerializedSample> ReaderBase::take_serialized(std::size_t max) const {
  std::vector<SerializedSample> out;
  take_serialized(out, max);
  return out;
}

std::size_t ReaderBase::take_serialized(std::vector<SerializedSample>& out, std::size_t max) const {
  if (max == 0) {
    out.clear();
    return 0;
  }
  std::vector<ddsi_serdata*> data(max, nullptr);
  std::vector<dds_sample_info_t> dds_infos(max);
  const dds_return_t n = dds_takecdr(reader_->entity(), data.data(), static_cast<uint32_t>(max),
                                     dds_infos.data(), DDS_ANY_STATE);
  if (n < 0) check_return(n, "takecdr on '" + topic_name_ + "'");
  out.resize(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].info = convert(dds_infos[i]);
    // An invalid sample's serdata holds only the key; leave its bytes empty rather than pass it as a sample.
    out[i].cdr.resize(out[i].info.valid_data ? ddsi_serdata_size(data[i]) : 0);
    if (out[i].info.valid_data) ddsi_serdata_to_ser(data[i], 0, out[i].cdr.size(), out[i].cdr.data());
    ddsi_serdata_unref(data[i]);
  }
  return out.size();
}

std::vector<std::array<std::uint8_t, 16>> ReaderBase::matched_writer_participants() const {
  return detail::matched_participants(reader_->entity(), dds_get_matched_publications,
                                      dds_get_matched_publication_data, "get_matched_publications",
                                      topic_name_);
}

std::int32_t ReaderBase::matched_writers() const {
  dds_subscription_matched_status_t status{};
  check_return(dds_get_subscription_matched_status(reader_->entity(), &status),
               "get_subscription_matched_status on '" + topic_name_ + "'");
  return static_cast<std::int32_t>(status.current_count);
}

}  // namespace ntvarm::transport
