// Sustained record rate of the recorder against a null subscriber, and replay timing error at rate 1:
//   build/bin/bench_recorder [--seconds S] [--messages N] [--joints J] [--rounds R] [--replay-seconds S]
//                            [--replay-hz F] [--realtime-priority P] [--spin-us U] [--domain D] [--keep DIR]
// prints one JSON object: record_msgs_per_s, null_msgs_per_s, ratio, lost, replay_jitter_p50_us,
// replay_jitter_p99_us, replay_jitter_max_us (plain `recorder play`), replay_realtime_jitter_* (`recorder
// play --realtime-priority P --spin-us U`), the load average, and the details of every phase.
//
// What is measured (record rate). This process is the publisher: one reliable keep-all writer of JointState
// (J joints in q, qd, q_true, qd_true; step = 0, 1, 2, ...) writing as fast as the reliable protocol lets it,
// for S seconds (or N messages). The subscriber is another process, in alternating phases with the same
// publisher code, QoS and messages (after an uncounted warm-up, R rounds of null then record, the order
// alternating from round to round; the rates are the means over the rounds):
//   - null: this program with --role null-subscriber, a reliable keep-all Reader<JointState> on a waitset
//     that only takes (deserialising, as every node does) and counts;
//   - record: `recorder record` (the real CLI: discovery, raw CDR take, MCAP writer with zstd chunks).
// Both subscribers are stopped the same way once every sample is acknowledged (SIGTERM / SIGINT; both drain
// their reader first). The CPU time (user + system, /proc/PID/stat) the subscriber process used from the
// first write to the stop, per message consumed, is reported too (*_cpu_us_per_msg): it depends much less on
// what else runs on the machine than the rates do. The rate of a phase is the number of distinct steps the
// subscriber consumed divided by the time from the first write to the subscriber's last take (CLOCK_REALTIME
// on both sides; for the recorder the last take is the largest MCAP log time). A subscriber that consumes
// slower than the writer writes finishes later and so shows a lower rate even though DDS acknowledged every
// sample into its reader history. lost = samples written but not consumed (missing steps), summed over the
// phases.
//
// What is measured (replay timing). A synthetic recording of JointState at F Hz for S seconds (log times
// exactly 1/F apart, one chunk per second as `record` writes them) is played by `recorder play --rate 1`; a
// child process (--role replay-subscriber) stamps each sample with CLOCK_REALTIME when its waitset wakes. The
// timing error of sample k is (arrival_k - arrival_0) - (log_k - log_0), taken relative to its median over
// the run (the median removes the constant delivery latency; what remains is the player's scheduling error
// plus the delivery jitter). The same statistics over the samples' source timestamps (the player's write
// times) are reported as source_jitter_*, to tell the player's scheduling from the delivery. The replay is
// run twice: plain, then with the player and the subscriber under SCHED_FIFO (skipped when not permitted) and
// the player busy-waiting the last U µs before each message. A monitor thread (SCHED_FIFO 99) reports the
// times a CPU stalled for more than 10 ms (machine_stalls_over_10ms, see StallMonitor); the
// *_excluding_stalls figures leave out the samples due during one.
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../tests/support/child_process.hpp"
#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/mcap/writer.hpp"
#include "ntvarm/node/writer_names.hpp"
#include "ntvarm/recorder/channel_qos.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/transport/transport.hpp"
#include "stall_monitor.hpp"

namespace tp = ntvarm::transport;
namespace mcap = ntvarm::mcap;
using nlohmann::json;

namespace {

// The node names the subscriber processes announce, so the publisher and the player wait for them by name.
constexpr const char* kNullSubscriber = "null_subscriber";
constexpr const char* kReplaySubscriber = "replay_subscriber";

tp::ParticipantSettings named(const std::string& node_name) {
  tp::ParticipantSettings settings;
  settings.node_name = node_name;
  return settings;
}

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// `program args...` with stdout in out_path and stderr in log_path.
std::unique_ptr<ntvarm::testing::ChildProcess> start(const std::string& program,
                                                     const std::vector<std::string>& args,
                                                     const std::string& out_path,
                                                     const std::string& log_path) {
  std::string cmd = "exec " + shell_quote(program);
  for (const std::string& a : args) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  cmd += " 2> ";
  cmd += shell_quote(log_path);
  return std::make_unique<ntvarm::testing::ChildProcess>("/bin/sh", std::vector<std::string>{"-c", cmd},
                                                         out_path);
}

tp::QosProfile stream_qos() {
  tp::QosProfile q = tp::QosProfile::keep_all();
  // A slow subscriber must slow the writer down, never make a write fail.
  q.max_blocking_time = std::chrono::seconds(30);
  return q;
}

tp::Sample<ntvarm::msg::JointState> make_state(int joints) {
  tp::Sample<ntvarm::msg::JointState> s;
  s->robot_id = 1;
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(joints, 0.1, 0.6);
  for (auto* seq : {&s->q, &s->qd, &s->q_true, &s->qd_true}) tp::assign_joints(*seq, v, "v");
  return s;
}

// Distinct steps seen and how many samples repeated one.
struct StepCount {
  std::vector<bool> seen;
  std::uint64_t distinct = 0, duplicates = 0;
  void add(std::uint64_t step) {
    if (step >= seen.size()) seen.resize(std::max<std::size_t>(step + 1, seen.size() * 2));
    if (seen[step]) {
      ++duplicates;
    } else {
      seen[step] = true;
      ++distinct;
    }
  }
};

// --- null subscriber (child process) ---

std::atomic<bool> g_stop{false};
void on_stop(int) { g_stop = true; }

int null_subscriber(unsigned domain) {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  tp::Participant p(tp::Domain(domain, tp::loopback_config()), named(kNullSubscriber));
  tp::Topic<ntvarm::msg::JointState> topic(p);
  tp::Reader<ntvarm::msg::JointState> reader(p, topic, stream_qos());
  tp::WaitSet ws(p);
  ws.attach(reader, 1);
  std::fprintf(stderr, "null subscriber ready\n");
  StepCount count;
  std::uint64_t first_take = 0, last_take = 0, received = 0;
  auto take_all = [&] {
    for (;;) {
      const std::size_t n = reader.take_each([&](const ntvarm::msg::JointState& s, const tp::SampleInfo&) {
        count.add(s.step);
        ++received;
      });
      if (n == 0) return;
      last_take = realtime_ns();
      if (first_take == 0) first_take = last_take;
    }
  };
  while (!g_stop) {
    ws.wait(std::chrono::milliseconds(50));
    take_all();
  }
  take_all();
  std::printf("%s\n", json{{"received", received},
                           {"distinct", count.distinct},
                           {"duplicates", count.duplicates},
                           {"first_take_ns", first_take},
                           {"last_take_ns", last_take}}
                          .dump()
                          .c_str());
  return 0;
}

// --- publisher side (this process) ---

// CPU seconds (user + system) a process used so far, from /proc/PID/stat; -1 when unreadable.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), {});
  const auto close = stat.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(stat.substr(close + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stod(f);
    if (i == 15) stime = std::stod(f);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Published {
  std::uint64_t messages = 0;
  std::uint64_t start_ns = 0, end_ns = 0;
  double subscriber_cpu_at_start_s = 0;
};

// Waits until the writer matched the reader of the subscriber named `subscriber_name` (by the node name its
// participant announces; the writer then keeps every sample for it, even before the reader matched the
// writer on its side), then writes as fast as the writer accepts for `seconds` or `messages`, then until
// every sample is acknowledged. Notes the CPU time the subscriber process used up to the first write.
Published publish(const tp::Participant& p, int joints, double seconds, std::uint64_t messages,
                  pid_t subscriber, const std::string& subscriber_name) {
  tp::Topic<ntvarm::msg::JointState> topic(p);
  tp::Writer<ntvarm::msg::JointState> writer(p, topic, stream_qos());
  ntvarm::node::WriterNames names(p);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!ntvarm::node::unreached_nodes(writer, names, {subscriber_name}).empty()) {
    if (std::chrono::steady_clock::now() > give_up)
      throw std::runtime_error("the reader of '" + subscriber_name +
                               "' did not match the publisher within 30 s");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  tp::Sample<ntvarm::msg::JointState> s = make_state(joints);
  Published out;
  out.subscriber_cpu_at_start_s = cpu_seconds(subscriber);
  out.start_ns = realtime_ns();
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                            std::chrono::duration<double>(seconds));
  for (std::uint64_t k = 0;; ++k) {
    if (messages > 0 ? k >= messages : (k % 64 == 0 && std::chrono::steady_clock::now() >= until)) break;
    s->step = k;
    s->source_wall_time_ns = static_cast<std::int64_t>(realtime_ns());
    writer.write(s);
    ++out.messages;
  }
  out.end_ns = realtime_ns();
  if (!writer.wait_for_acknowledgments(std::chrono::seconds(60))) {
    throw std::runtime_error("the subscriber did not acknowledge every sample within 60 s");
  }
  return out;
}

json phase_result(const std::string& kind, const Published& pub, std::uint64_t distinct,
                  std::uint64_t duplicates, std::uint64_t last_consumed_ns) {
  const double span_s =
      static_cast<double>(last_consumed_ns - std::min(last_consumed_ns, pub.start_ns)) * 1e-9;
  const double write_s = static_cast<double>(pub.end_ns - pub.start_ns) * 1e-9;
  return json{{"subscriber", kind},
              {"published", pub.messages},
              {"consumed", distinct},
              {"duplicates", duplicates},
              {"lost", pub.messages - std::min(pub.messages, distinct)},
              {"write_msgs_per_s", write_s > 0 ? static_cast<double>(pub.messages) / write_s : 0.0},
              {"msgs_per_s", span_s > 0 ? static_cast<double>(distinct) / span_s : 0.0},
              {"consume_lag_ms",
               static_cast<double>(last_consumed_ns - std::min(last_consumed_ns, pub.end_ns)) * 1e-6}};
}

struct Settings {
  std::string bin, self, dir;
  unsigned domain = 0;
  int joints = 6;
  double seconds = 2.0;
  std::uint64_t messages = 0;
};

json null_phase(const tp::Participant& p, const Settings& s, int round) {
  const std::string stem = s.dir + "/null_" + std::to_string(round);
  auto child = start(s.self, {"--role", "null-subscriber", "--domain", std::to_string(s.domain)},
                     stem + ".json", stem + ".log");
  const Published pub = publish(p, s.joints, s.seconds, s.messages, child->pid(), kNullSubscriber);
  const double cpu = cpu_seconds(child->pid()) - pub.subscriber_cpu_at_start_s;
  child->kill(SIGTERM);
  if (child->wait_for(std::chrono::seconds(60)) != 0)
    throw std::runtime_error("null subscriber failed: " + stem);
  const json r = json::parse(ntvarm::testing::read_file(stem + ".json"));
  json out = phase_result("null", pub, r.at("distinct"), r.at("duplicates"), r.at("last_take_ns"));
  out["subscriber_cpu_us_per_msg"] = cpu * 1e6 / std::max<double>(1.0, out.at("consumed").get<double>());
  return out;
}

json record_phase(const tp::Participant& p, const Settings& s, int round) {
  const std::string stem = s.dir + "/record_" + std::to_string(round);
  auto child = start(s.bin + "/recorder",
                     {"record", "--domain", std::to_string(s.domain), "--output", stem + ".mcap", "--topics",
                      "ntvarm/joint_state"},
                     stem + ".out", stem + ".log");
  const Published pub = publish(p, s.joints, s.seconds, s.messages, child->pid(), "recorder");
  const double cpu = cpu_seconds(child->pid()) - pub.subscriber_cpu_at_start_s;
  child->kill(SIGINT);
  if (child->wait_for(std::chrono::seconds(120)) != 0) throw std::runtime_error("recorder failed: " + stem);
  mcap::Reader reader = mcap::Reader::open(stem + ".mcap");
  StepCount count;
  std::uint64_t last_log = 0;
  mcap::ReadFilter filter;
  filter.topics = {"ntvarm/joint_state"};
  reader.for_each_message(filter, mcap::ReadOrder::kFile, [&](const mcap::MessageView& m) {
    const auto state = tp::deserialize<ntvarm::msg::JointState>(
        {reinterpret_cast<const std::byte*>(m.data.data()), m.data.size()});
    count.add(state->step);
    last_log = std::max(last_log, m.header.log_time);
  });
  json r = phase_result("record", pub, count.distinct, count.duplicates, last_log);
  r["subscriber_cpu_us_per_msg"] = cpu * 1e6 / std::max<double>(1.0, r.at("consumed").get<double>());
  r["file_bytes"] = std::filesystem::file_size(stem + ".mcap");
  r["file_issues"] = reader.issues().size();
  return r;
}

// --- replay timing ---

std::span<const std::uint8_t> u8(const std::vector<std::byte>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size()};
}

// A recording laid out as `recorder record` writes it: JointState at `hz` for `seconds`, log times exactly
// 1/hz apart, one chunk per second of log time (record closes a chunk at least every second).
std::uint64_t write_replay_file(const std::string& path, int joints, double hz, double seconds) {
  mcap::Writer w(path);
  const mcap::Bytes idl = ntvarm::recorder::schema_data();
  const auto schema = w.add_schema("ntvarm::msg::JointState", "omgidl", idl);
  mcap::KeyValueMap meta = ntvarm::recorder::qos_to_metadata(tp::QosProfile::keep_all());
  meta["type_name"] = "ntvarm::msg::JointState";
  const auto channel = w.add_channel("ntvarm/joint_state", schema, "cdr", meta);
  tp::Sample<ntvarm::msg::JointState> s = make_state(joints);
  const auto n = static_cast<std::uint64_t>(hz * seconds);
  const auto per_chunk = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(hz));
  const double period_ns = 1e9 / hz;
  const mcap::Timestamp t0 = 1700000000000000000ull;
  for (std::uint64_t k = 0; k < n; ++k) {
    s->step = k;
    const auto t = t0 + static_cast<mcap::Timestamp>(static_cast<double>(k) * period_ns);
    w.write(channel, static_cast<std::uint32_t>(k), t, t, u8(tp::serialize(s.get())));
    if ((k + 1) % per_chunk == 0) w.flush();
  }
  w.close();
  return n;
}

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  std::size_t samples = 0;
};

// |x - median(x)| in µs over the samples not excluded: p50, p99, max.
Percentiles deviations(const std::vector<double>& x_ns, const std::vector<bool>& excluded) {
  std::vector<double> kept;
  for (std::size_t k = 0; k < x_ns.size(); ++k) {
    if (!excluded[k]) kept.push_back(x_ns[k]);
  }
  if (kept.empty()) return {};
  std::vector<double> sorted = kept;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (double& v : kept) v = std::abs(v - median) * 1e-3;
  std::sort(kept.begin(), kept.end());
  auto at = [&](double q) {
    return kept[std::min(kept.size() - 1, static_cast<std::size_t>(q * static_cast<double>(kept.size())))];
  };
  return {at(0.5), at(0.99), kept.back(), kept.size()};
}

bool enter_fifo(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  return sched_setscheduler(0, SCHED_FIFO, &p) == 0;
}

// Child process: receives the played samples and writes, per sample, its step, the CLOCK_REALTIME when the
// waitset woke for it and its source timestamp. Under SCHED_FIFO when `priority` > 0, set before the
// participant so the DDS receive thread inherits it.
int replay_subscriber(unsigned domain, std::uint64_t expected, int priority, const std::string& csv) {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  if (priority > 0 && !enter_fifo(priority)) {
    throw std::runtime_error(std::string("SCHED_FIFO refused: ") + std::strerror(errno));
  }
  tp::Participant p(tp::Domain(domain, tp::loopback_config()), named(kReplaySubscriber));
  tp::Topic<ntvarm::msg::JointState> topic(p);
  tp::Reader<ntvarm::msg::JointState> reader(p, topic, stream_qos());
  tp::WaitSet ws(p);
  ws.attach(reader, 1);
  std::fprintf(stderr, "replay subscriber ready\n");
  struct Arrival {
    std::uint64_t step, arrival_ns, source_ns;
  };
  std::vector<Arrival> arrivals;
  arrivals.reserve(expected);
  StepCount count;
  while (count.distinct < expected && !g_stop) {
    if (ws.wait(std::chrono::milliseconds(100)).empty()) continue;
    const std::uint64_t now = realtime_ns();
    reader.take_each([&](const ntvarm::msg::JointState& m, const tp::SampleInfo& info) {
      count.add(m.step);
      arrivals.push_back({m.step, now, static_cast<std::uint64_t>(info.source_timestamp_ns)});
    });
  }
  std::ofstream out(csv);
  out << "step,arrival_ns,source_ns\n";
  for (const Arrival& a : arrivals) out << a.step << ',' << a.arrival_ns << ',' << a.source_ns << '\n';
  std::printf("%s\n", json{{"received", count.distinct}, {"duplicates", count.duplicates}}.dump().c_str());
  return 0;
}

using ntvarm::bench::StallMonitor;

bool wait_for_text(const std::string& path, const std::string& text, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (ntvarm::testing::read_file(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// `recorder play --rate 1 file player_args...` timed by a replay-subscriber process (see the comment at the
// top). Samples due while the machine stalled are counted apart; the *_excluding_stalls figures leave them
// out (the headline figures do not).
json replay_phase(const Settings& s, const std::string& name, const std::string& file, std::uint64_t n,
                  double hz, const std::vector<std::string>& player_args, int subscriber_priority) {
  const std::string stem = s.dir + "/replay_" + name;
  auto subscriber = start(
      s.self,
      {"--role", "replay-subscriber", "--domain", std::to_string(s.domain), "--expect", std::to_string(n),
       "--realtime-priority", std::to_string(subscriber_priority), "--csv", stem + ".csv"},
      stem + ".json", stem + "_subscriber.log");
  if (!wait_for_text(stem + "_subscriber.log", "ready", std::chrono::seconds(30))) {
    subscriber->wait_for(std::chrono::seconds(5));
    return json{{"skipped", ntvarm::testing::read_file(stem + "_subscriber.log")}};
  }
  StallMonitor monitor(std::chrono::milliseconds(10));
  std::vector<std::string> args{"play",   file, "--domain",   std::to_string(s.domain),
                                "--rate", "1",  "--wait-for", kReplaySubscriber};
  args.insert(args.end(), player_args.begin(), player_args.end());
  auto player = start(s.bin + "/recorder", args, stem + "_play.out", stem + "_play.log");
  const int rc =
      player->wait_for(std::chrono::seconds(static_cast<int>(static_cast<double>(n) / hz) * 3 + 60));
  monitor.stop();
  if (rc != 0) {
    subscriber->kill(SIGTERM);
    subscriber->wait_for(std::chrono::seconds(10));
    const std::string log = ntvarm::testing::read_file(stem + "_play.log");
    if (log.find("SCHED_FIFO refused") != std::string::npos) return json{{"skipped", log}};
    throw std::runtime_error("recorder play failed (" + std::to_string(rc) + "); see " + stem + "_play.log");
  }
  // The player waited for every acknowledgment: the subscriber has everything or never will.
  if (subscriber->wait_for(std::chrono::seconds(5)) < 0) {
    subscriber->kill(SIGTERM);
    subscriber->wait_for(std::chrono::seconds(10));
  }
  const json counts = json::parse(ntvarm::testing::read_file(stem + ".json"));

  // Timing error of each sample against the recorded schedule, anchored at the first sample (the median is
  // taken out in deviations()).
  const double period_ns = 1e9 / hz;
  std::ifstream csv(stem + ".csv");
  std::string line;
  std::getline(csv, line);
  std::vector<double> arrival_error, source_error;
  std::vector<std::uint64_t> due_wall;
  std::uint64_t arrival0 = 0, source0 = 0;
  for (std::uint64_t step = 0, arrival = 0, source = 0; std::getline(csv, line);) {
    if (std::sscanf(line.c_str(), "%lu,%lu,%lu", &step, &arrival, &source) != 3) continue;
    const double due = static_cast<double>(step) * period_ns;
    if (arrival_error.empty()) {
      arrival0 = arrival - static_cast<std::uint64_t>(due);
      source0 = source - static_cast<std::uint64_t>(due);
    }
    arrival_error.push_back(static_cast<double>(static_cast<std::int64_t>(arrival - arrival0)) - due);
    source_error.push_back(static_cast<double>(static_cast<std::int64_t>(source - source0)) - due);
    due_wall.push_back(arrival0 + static_cast<std::uint64_t>(due));
  }
  std::vector<bool> none(arrival_error.size(), false), in_stall(arrival_error.size(), false);
  json stalls = json::array();
  std::size_t stalled_samples = 0;
  if (!due_wall.empty()) {
    for (const auto& st : monitor.between(due_wall.front(), due_wall.back())) {
      stalls.push_back(
          json{{"at_s", static_cast<double>(st.start_ns - std::min(st.start_ns, due_wall.front())) * 1e-9},
               {"ms", static_cast<double>(st.end_ns - st.start_ns) * 1e-6},
               {"cpu", st.cpu}});
      // Due from shortly before the stall to its end: published (or received) late through no fault of the
      // player.
      for (std::size_t k = 0; k < due_wall.size(); ++k) {
        if (due_wall[k] + 1000000 >= st.start_ns && due_wall[k] <= st.end_ns) in_stall[k] = true;
      }
    }
    stalled_samples = static_cast<std::size_t>(std::count(in_stall.begin(), in_stall.end(), true));
  }
  const Percentiles a = deviations(arrival_error, none), src = deviations(source_error, none);
  const Percentiles ax = deviations(arrival_error, in_stall), srcx = deviations(source_error, in_stall);
  const std::uint64_t received = counts.at("received");
  return json{{"player_args", player_args},
              {"subscriber_priority", subscriber_priority},
              {"messages", n},
              {"received", received},
              {"duplicates", counts.at("duplicates")},
              {"lost", n - std::min(n, received)},
              {"jitter_p50_us", a.p50},
              {"jitter_p99_us", a.p99},
              {"jitter_max_us", a.max},
              {"source_jitter_p50_us", src.p50},
              {"source_jitter_p99_us", src.p99},
              {"source_jitter_max_us", src.max},
              {"machine_stalls_over_10ms", stalls},
              {"stall_monitor_realtime", monitor.realtime()},
              {"samples_due_in_stalls", stalled_samples},
              {"jitter_p99_us_excluding_stalls", ax.p99},
              {"jitter_max_us_excluding_stalls", ax.max},
              {"source_jitter_p99_us_excluding_stalls", srcx.p99},
              {"source_jitter_max_us_excluding_stalls", srcx.max}};
}

double mean_of(const json& phases, const std::string& kind, const std::string& key = "msgs_per_s") {
  double sum = 0;
  int n = 0;
  for (const json& r : phases) {
    if (r.at("subscriber") == kind) {
      sum += r.at(key).get<double>();
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_recorder: record rate against a null subscriber, replay timing at rate 1"};
  Settings s;
  s.domain = static_cast<unsigned>(tp::test_domain_id());
  std::string role, keep, csv;
  int rounds = 4, realtime_priority = 20;
  std::int64_t spin_us = 300;
  std::uint64_t expect = 0;
  double replay_seconds = 3.0, replay_hz = 1000.0;
  app.add_option("--seconds", s.seconds, "publish for this long per phase")->capture_default_str();
  app.add_option("--messages", s.messages, "publish this many per phase instead (0: use --seconds)");
  app.add_option("--joints", s.joints, "joints per JointState (1..MAX_JOINTS)")->capture_default_str();
  app.add_option("--rounds", rounds, "null/record phase pairs, alternating (0: replay only)")
      ->capture_default_str();
  app.add_option("--replay-seconds", replay_seconds, "length of the replayed recording")
      ->capture_default_str();
  app.add_option("--replay-hz", replay_hz, "message rate of the replayed recording")->capture_default_str();
  app.add_option("--realtime-priority", realtime_priority,
                 "SCHED_FIFO priority of the second replay (player and subscriber); 0: skip it")
      ->capture_default_str();
  app.add_option("--spin-us", spin_us, "play --spin-us of the second replay")->capture_default_str();
  app.add_option("--domain", s.domain, "DDS domain id (default: derived from the pid)");
  app.add_option("--keep", keep, "keep the files of the run in this directory");
  app.add_option("--role", role, "internal: null-subscriber or replay-subscriber");
  app.add_option("--expect", expect, "internal (replay-subscriber): samples to wait for");
  app.add_option("--csv", csv, "internal (replay-subscriber): per-sample timing errors");
  CLI11_PARSE(app, argc, argv);
  try {
    if (role == "null-subscriber") return null_subscriber(s.domain);
    if (role == "replay-subscriber") {
      return replay_subscriber(s.domain, expect, realtime_priority, csv);
    }
    if (!role.empty()) throw std::invalid_argument("--role: unknown role '" + role + "'");
    if (s.joints < 1 || rounds < 0 || !(s.seconds > 0) || !(replay_hz > 0) || !(replay_seconds > 0) ||
        realtime_priority < 0 || spin_us < 0) {
      throw std::invalid_argument(
          "--joints, --seconds, --replay-hz and --replay-seconds must be > 0, --rounds, --realtime-priority "
          "and --spin-us >= 0");
    }
    s.self = std::filesystem::canonical("/proc/self/exe").string();
    s.bin = std::filesystem::path(s.self).parent_path().string();
    if (!std::filesystem::exists(s.bin + "/recorder")) {
      throw std::runtime_error("no recorder next to " + s.self);
    }
    if (keep.empty()) {
      char tmpl[] = "/tmp/bench_recorder_XXXXXX";
      if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("cannot create a temporary directory");
      s.dir = tmpl;
    } else {
      std::filesystem::create_directories(keep);
      s.dir = keep;
    }
    const std::string load_start = load_average();
    json phases = json::array();
    {
      const tp::Participant p(s.domain, tp::loopback_config());
      // Not counted: the first phase of a run was consistently slower (the publisher process warming up).
      if (rounds > 0) {
        Settings warm_up = s;
        warm_up.seconds = std::min(s.seconds, 1.0);
        warm_up.messages = 0;
        null_phase(p, warm_up, -1);
      }
      // Alternating order (null, record, record, null, ...), so a drift of the machine's load over the run
      // weighs on both alike.
      for (int r = 0; r < rounds; ++r) {
        if (r % 2 == 0) {
          phases.push_back(null_phase(p, s, r));
          phases.push_back(record_phase(p, s, r));
        } else {
          phases.push_back(record_phase(p, s, r));
          phases.push_back(null_phase(p, s, r));
        }
      }
    }
    const std::string load_replay = load_average();
    const std::string file = s.dir + "/replay.mcap";
    const std::uint64_t n = write_replay_file(file, s.joints, replay_hz, replay_seconds);
    const json replay = replay_phase(s, "default", file, n, replay_hz, {}, 0);
    json replay_rt = json{{"skipped", "--realtime-priority 0"}};
    if (realtime_priority > 0) {
      replay_rt = replay_phase(
          s, "realtime", file, n, replay_hz,
          {"--realtime-priority", std::to_string(realtime_priority), "--spin-us", std::to_string(spin_us)},
          realtime_priority);
    }
    std::uint64_t lost = 0;
    for (const json& r : phases) lost += r.at("lost").get<std::uint64_t>();
    const double record_rate = mean_of(phases, "record"), null_rate = mean_of(phases, "null");
    auto field = [](const json& j, const char* key) { return j.contains(key) ? j.at(key) : json(nullptr); };
    json out{{"record_msgs_per_s", record_rate},
             {"null_msgs_per_s", null_rate},
             {"ratio", null_rate > 0 ? record_rate / null_rate : 0.0},
             {"lost", lost},
             {"record_cpu_us_per_msg", mean_of(phases, "record", "subscriber_cpu_us_per_msg")},
             {"null_cpu_us_per_msg", mean_of(phases, "null", "subscriber_cpu_us_per_msg")},
             {"replay_jitter_p50_us", field(replay, "jitter_p50_us")},
             {"replay_jitter_p99_us", field(replay, "jitter_p99_us")},
             {"replay_jitter_max_us", field(replay, "jitter_max_us")},
             {"replay_lost", field(replay, "lost")},
             {"replay_realtime_jitter_p50_us", field(replay_rt, "jitter_p50_us")},
             {"replay_realtime_jitter_p99_us", field(replay_rt, "jitter_p99_us")},
             {"replay_realtime_jitter_max_us", field(replay_rt, "jitter_max_us")},
             {"joints", s.joints},
             {"seconds_per_phase", s.seconds},
             {"messages_per_phase", s.messages},
             {"load_average_start", load_start},
             {"load_average_replay", load_replay},
             {"load_average_end", load_average()},
             {"phases", phases},
             {"replay", replay},
             {"replay_realtime", replay_rt}};
    std::printf("%s\n", out.dump(2).c_str());
    if (keep.empty()) std::filesystem::remove_all(s.dir);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_recorder: error: %s\n", e.what());
    return 2;
  }
}
