// The relays of the loop's traffic (JointState, JointCommand), impaired per robot (the DDS key): each robot's
// samples form one stream with its own ImpairmentChain and, in lockstep, its own LockstepLink.
#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <span>

#include "ntvarm/node/wall_clock.hpp"
#include "ntvarm/transport/data_listener.hpp"
#include "ntvarm/transport/serialized_reader.hpp"
#include "ntvarm/transport/serialized_writer.hpp"
#include "ntvarm/transport/transport.hpp"
#include "ntvarm/wire/impairment_chain.hpp"
#include "ntvarm/wire/lockstep_link.hpp"
#include "ntvarm/wire/relay.hpp"
#include "ntvarm/wire/release_queue.hpp"

namespace ntvarm::wire {

namespace tp = ntvarm::transport;

namespace {

// What the relay needs to know of a loop message: its flag bits and how an output is stamped for a step.
template <class T>
struct LoopMessage;

template <>
struct LoopMessage<msg::JointState> {
  static constexpr std::uint32_t stale = ntvarm_msg_STATE_STALE, delayed = ntvarm_msg_STATE_DELAYED,
                                 initial = ntvarm_msg_STATE_INITIAL;
  // The output answers the current step: the step and its simulated time (the controller's clock), the
  // content (q, qd, q_true, qd_true, source_wall_time_ns: when it was measured) of an older one.
  struct Stamp {
    std::uint64_t step;
    double sim_time;
  };
  static Stamp stamp(const msg::JointState& current) { return {current.step, current.sim_time}; }
  static void restamp(msg::JointState& out, const Stamp& current) {
    out.step = current.step;
    out.sim_time = current.sim_time;
  }
  static bool add_noise(msg::JointState& s, ImpairmentChain& chain) {
    const bool noised = chain.add_noise(std::span<double>(s.q._buffer, s.q._buffer ? s.q._length : 0),
                                        std::span<double>(s.qd._buffer, s.qd._buffer ? s.qd._length : 0));
    if (noised) s.flags |= ntvarm_msg_STATE_NOISY;
    return noised;
  }
};

template <>
struct LoopMessage<msg::JointCommand> {
  static constexpr std::uint32_t stale = ntvarm_msg_COMMAND_STALE, delayed = ntvarm_msg_COMMAND_DELAYED,
                                 initial = ntvarm_msg_COMMAND_INITIAL;
  // The plant takes only the command of its current step: re-stamped, the torque (and sequence number,
  // source, controller) of the command delivered.
  struct Stamp {
    std::uint64_t step;
  };
  static Stamp stamp(const msg::JointCommand& current) { return {current.step}; }
  static void restamp(msg::JointCommand& out, const Stamp& current) { out.step = current.step; }
  static bool add_noise(msg::JointCommand&, ImpairmentChain&) { return false; }
};

tp::QosProfile qos_for(RelayQos q);

// A link never pushes back on its sender, and a dead observer of its output (the recorder) must not stall
// the loop, in realtime or lockstep: the wire's writers never block (QosProfile::never_blocking).
tp::QosProfile writer_qos(const tp::Participant& participant, RelayQos q) {
  if (q == RelayQos::keep_all) return participant.never_blocking();
  return qos_for(q);
}

tp::QosProfile qos_for(RelayQos q) {
  switch (q) {
    case RelayQos::keep_all:
      return tp::QosProfile::keep_all();
    case RelayQos::reliable:
      return tp::QosProfile::reliable();
    case RelayQos::best_effort:
      return tp::QosProfile::best_effort();
    case RelayQos::latched:
      return tp::QosProfile::latched();
  }
  return tp::QosProfile::keep_all();
}

template <class T>
class LoopRelay final : public Relay {
 public:
  LoopRelay(const tp::Participant& participant, const WireConfig& config, const RelaySpec& spec)
      : Relay(config, spec),
        participant_(participant),
        qos_(qos_for(spec.qos)),
        writer_qos_(writer_qos(participant, spec.qos)),
        input_topic_handle_(participant, input_topic_),
        output_topic_handle_(participant, output_topic_),
        reader_(participant, input_topic_handle_, qos_) {
    if (spec.direction == Direction::state) writer_.emplace(participant_, output_topic_handle_, writer_qos_);
  }

  const tp::ReaderBase& input() const override { return reader_; }
  const tp::WriterBase* output() const override { return writer_ ? &*writer_ : nullptr; }
  void set_input_listener(std::function<void()> callback) override {
    input_listener_ = callback ? tp::DataListener(reader_, std::move(callback)) : tp::DataListener();
  }

  bool far_side_ready(int expect) const override {
    return spec_.direction == Direction::state ? writer_->matched_readers() >= expect
                                               : reader_.matched_writers() >= expect;
  }

  void open_plant_side() override {
    if (!writer_) writer_.emplace(participant_, output_topic_handle_, writer_qos_);
  }

  void take(std::int64_t now_ns) override {
    reader_.take_each_in_place(
        [&](tp::Sample<T>& sample, const tp::SampleInfo& info) { handle(sample, info, now_ns); });
    release(now_ns);
  }

  void release(std::int64_t now_ns) override {
    for (auto& [robot, c] : channels_) {
      while (auto p = c.queue.pop_due(now_ns)) {
        const tp::Sample<T>& s = p->sample;
        note_lateness(s->step, static_cast<double>(wall_time_ns() - p->ideal_wall_ns) * 1e-3);
        if (c.newest_released && s->step < *c.newest_released) ++counters_.reordered;
        c.newest_released = c.newest_released ? std::max(*c.newest_released, s->step) : s->step;
        if (s->flags & LoopMessage<T>::delayed) ++counters_.delayed;
        write(s);
      }
    }
    counters_.pending = 0;
    for (const auto& [robot, c] : channels_) counters_.pending += c.queue.size();
  }

  void count_published(tp::PublishedCounts& counts) const override {
    if (writer_) counts.add(*writer_);
  }
  std::optional<std::int64_t> next_due() const override {
    std::optional<std::int64_t> due;
    for (const auto& [robot, c] : channels_) {
      const auto d = c.queue.next_due();
      if (d && (!due || *d < *due)) due = d;
    }
    return due;
  }

 protected:
  void reconfigure(const ImpairmentSettings& settings) override {
    for (auto& [robot, c] : channels_) c.chain.reconfigure(settings);
  }

 private:
  // A realtime sample waiting for its due time, and when it should leave by the wall clock (send time + its
  // delay), against which its lateness is measured.
  struct Pending {
    tp::Sample<T> sample;
    std::int64_t ideal_wall_ns = 0;
  };
  struct Channel {
    ImpairmentChain chain;
    LockstepLink<tp::Sample<T>> link;
    ReleaseQueue<Pending> queue;
    std::optional<std::uint64_t> last_input, newest_released;
  };

  Channel& channel(std::uint32_t robot) {
    auto it = channels_.find(robot);
    if (it == channels_.end()) {
      const std::string label =
          spec_.topic + "/" + to_string(spec_.direction) + "/robot" + std::to_string(robot);
      it = channels_
               .emplace(robot, Channel{ImpairmentChain(active(), config_.seed, label),
                                       LockstepLink<tp::Sample<T>>(config_.dt),
                                       {},
                                       {},
                                       {}})
               .first;
    }
    return it->second;
  }

  void write(const tp::Sample<T>& s) {
    if (!writer_) {
      ++counters_.ignored;
      return;
    }
    // A reliable write blocks (up to its max blocking time) while a dead reader has not been dropped; the
    // wire must outlive its peers, so it counts and carries on.
    try {
      writer_->write(s);
      ++counters_.forwarded;
    } catch (const std::exception&) {
      ++counters_.ignored;
    }
  }

  // Realtime: how long ago the sample was sent (its DDS source timestamp, CLOCK_REALTIME), so a delay counts
  // from the send as on a real link and the hop into the wire is part of it rather than added to it. Zero
  // when the clocks do not compare (a stamp in the future or older than a second: another host's clock).
  static std::int64_t age_ns(const tp::SampleInfo& info) {
    if (info.source_timestamp_ns <= 0) return 0;
    const std::int64_t age = wall_time_ns() - info.source_timestamp_ns;
    return age < 0 || age > 1'000'000'000 ? 0 : age;
  }

  // `content`: the reader's slot, passed on without a copy: the lockstep link swaps it with the content it
  // replaces (whose buffers the reader's next take fills), the realtime queue takes it.
  void handle(tp::Sample<T>& content, const tp::SampleInfo& info, std::int64_t now_ns) {
    const std::uint64_t step = content->step;
    apply_due_changes(step);
    Channel& c = channel(content->robot_id);
    if (config_.mode == Mode::lockstep && c.last_input && step <= *c.last_input) {
      ++counters_.ignored;  // a repeated or old step: the far side already has its answer
      return;
    }
    ++counters_.received;
    c.last_input = step;
    const auto stamp = LoopMessage<T>::stamp(*content);
    if (LoopMessage<T>::add_noise(content.get(), c.chain)) ++counters_.noised;
    const double t = config_.mode == Mode::lockstep ? static_cast<double>(step) * config_.dt
                                                    : static_cast<double>(now_ns) * 1e-9;
    const InputFate fate = c.chain.decide(t);
    if (fate.rate_limited) ++counters_.rate_limited;
    if (fate.lost) ++counters_.dropped;
    if (config_.mode == Mode::lockstep) {
      const auto d = c.link.step_swapping(step, content, fate);
      counters_.delayed += d.delayed ? 1 : 0;
      counters_.reordered += d.reordered ? 1 : 0;
      counters_.held += (d.stale || d.initial) ? 1 : 0;
      counters_.superseded += d.superseded;
      counters_.duplicated += static_cast<std::uint64_t>(d.copies - 1);
      if (d.content_step == step && !d.stale && !d.initial && !d.delayed) {
        // This step's own input, delivered on time: already stamped for it and flagged as it came.
        for (int i = 0; i < d.copies; ++i) write(*d.content);
      } else {
        tp::Sample<T> out(*d.content);
        LoopMessage<T>::restamp(out.get(), stamp);
        if (d.stale) out->flags |= LoopMessage<T>::stale;
        if (d.initial) out->flags |= LoopMessage<T>::initial;
        if (d.delayed) out->flags |= LoopMessage<T>::delayed;
        for (int i = 0; i < d.copies; ++i) write(out);
      }
    } else if (fate.delivered()) {
      if (fate.delay > 0.0) content->flags |= LoopMessage<T>::delayed;
      const std::int64_t delay_ns = static_cast<std::int64_t>(fate.delay * 1e9), age = age_ns(info);
      // The age is read now, so the due time counts from now on the steady clock too: now_ns is the take's
      // stamp, earlier by the time the samples handled before this one took (on a loaded machine tenths of a
      // millisecond, by which the sample would leave before its send time + its draw).
      const std::int64_t steady_now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::steady_clock::now().time_since_epoch())
                                          .count();
      const std::int64_t due = steady_now + std::max<std::int64_t>(0, delay_ns - age);
      const std::int64_t ideal = wall_time_ns() - age + delay_ns;
      counters_.duplicated += static_cast<std::uint64_t>(fate.copies - 1);
      for (int i = 1; i < fate.copies; ++i) c.queue.push(due, Pending{content, ideal});
      c.queue.push(due, Pending{std::move(content), ideal});
    }
    input_done(step);
  }

  const tp::Participant& participant_;
  tp::QosProfile qos_, writer_qos_;
  tp::Topic<T> input_topic_handle_, output_topic_handle_;
  tp::Reader<T> reader_;
  std::optional<tp::Writer<T>> writer_;
  std::map<std::uint32_t, Channel> channels_;
  tp::DataListener input_listener_;  // last: it goes before what the callback's take() uses
};

// Any other ntvarm type: samples go on as CDR bytes, unimpaired.
class PassThroughRelay final : public Relay {
 public:
  PassThroughRelay(const tp::Participant& participant, const WireConfig& config, const RelaySpec& spec)
      : Relay(config, spec),
        participant_(participant),
        qos_(qos_for(spec.qos)),
        input_topic_handle_(participant, *spec.message_type().descriptor, input_topic_),
        output_topic_handle_(participant, *spec.message_type().descriptor, output_topic_),
        reader_(participant, input_topic_handle_, qos_) {
    if (spec.direction == Direction::state) writer_.emplace(participant_, output_topic_handle_, qos_);
  }

  const tp::ReaderBase& input() const override { return reader_; }
  const tp::WriterBase* output() const override { return writer_ ? &*writer_ : nullptr; }
  void set_input_listener(std::function<void()> callback) override {
    input_listener_ = callback ? tp::DataListener(reader_, std::move(callback)) : tp::DataListener();
  }
  bool far_side_ready(int expect) const override {
    return spec_.direction == Direction::state ? writer_->matched_readers() >= expect
                                               : reader_.matched_writers() >= expect;
  }
  void open_plant_side() override {
    if (!writer_) writer_.emplace(participant_, output_topic_handle_, qos_);
  }
  void take(std::int64_t) override {
    for (const tp::SerializedSample& s : reader_.take_serialized()) {
      if (!s.info.valid_data) continue;
      ++counters_.received;
      if (!writer_) {
        ++counters_.ignored;
        continue;
      }
      try {
        writer_->write_cdr(s.cdr);
        ++counters_.forwarded;
      } catch (const std::exception&) {
        ++counters_.ignored;
      }
    }
  }
  void release(std::int64_t) override {}
  std::optional<std::int64_t> next_due() const override { return std::nullopt; }
  void count_published(tp::PublishedCounts& counts) const override {
    if (writer_) counts.add(*writer_);
  }

 protected:
  void reconfigure(const ImpairmentSettings&) override {}

 private:
  const tp::Participant& participant_;
  tp::QosProfile qos_;
  tp::UntypedTopic input_topic_handle_, output_topic_handle_;
  tp::SerializedReader reader_;
  std::optional<tp::SerializedWriter> writer_;
  tp::DataListener input_listener_;  // last: it goes before what the callback's take() uses
};

}  // namespace

std::unique_ptr<Relay> make_relay(const tp::Participant& participant, const WireConfig& config,
                                  const RelaySpec& spec) {
  switch (spec.message_type().kind) {
    case PayloadKind::joint_state:
      return std::make_unique<LoopRelay<msg::JointState>>(participant, config, spec);
    case PayloadKind::joint_command:
      return std::make_unique<LoopRelay<msg::JointCommand>>(participant, config, spec);
    case PayloadKind::pass_through:
      return std::make_unique<PassThroughRelay>(participant, config, spec);
  }
  return nullptr;
}

}  // namespace ntvarm::wire
