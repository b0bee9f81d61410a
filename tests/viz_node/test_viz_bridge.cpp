// The Foxglove sessions without sockets: what a client gets for what it sends, per client, with a sink that
// records every frame and reports a queue size the test chooses.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "ntvarm/viz/bridge.hpp"

namespace ntvarm::viz {
namespace {

using nlohmann::json;

struct RecordingSink : ClientSink {
  std::map<ClientId, std::vector<std::string>> texts;
  std::map<ClientId, std::vector<std::vector<std::uint8_t>>> frames;
  std::map<ClientId, std::size_t> queued;  // what buffered_bytes reports
  std::vector<ClientId> closed;
  bool send_text(ClientId c, const std::string& t) override {
    texts[c].push_back(t);
    return true;
  }
  bool send_binary(ClientId c, std::span<const std::uint8_t> f) override {
    frames[c].emplace_back(f.begin(), f.end());
    return true;
  }
  std::size_t buffered_bytes(ClientId c) const override { return queued.count(c) ? queued.at(c) : 0; }
  void close(ClientId c, std::uint16_t, const std::string&) override { closed.push_back(c); }
  json last(ClientId c) const { return json::parse(texts.at(c).back()); }
};

class BridgeTest : public ::testing::Test {
 protected:
  BridgeTest() {
    BridgeOptions o;
    o.max_queued_bytes = 1000;
    o.publishable_topics = {"ntvarm/controller_select"};
    bridge = std::make_unique<Bridge>(
        sink, o, [this](ClientId c, const ClientChannel& ch, std::span<const std::uint8_t> p) {
          published.push_back({c, ch.topic, std::string(p.begin(), p.end())});
          return std::string(p.begin(), p.end()) == "bad" ? std::string("refused") : std::string();
        });
    channel = bridge->add_channel(
        {0, "ntvarm/joint_state", "cdr", "ntvarm::msg::JointState", "module x {};", "omgidl"});
  }
  void subscribe(ClientId c, std::uint32_t sub) {
    bridge->on_text(
        c, json{{"op", "subscribe"}, {"subscriptions", {{{"id", sub}, {"channelId", channel}}}}}.dump());
  }
  struct Published {
    ClientId client;
    std::string topic, payload;
  };
  RecordingSink sink;
  std::unique_ptr<Bridge> bridge;
  std::uint32_t channel = 0;
  std::vector<Published> published;
};

TEST_F(BridgeTest, NewClientGetsServerInfoThenTheChannels) {
  bridge->on_open(1);
  ASSERT_EQ(sink.texts[1].size(), 2u);
  const json info = json::parse(sink.texts[1][0]);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json::array({"clientPublish"}));
  const json adv = json::parse(sink.texts[1][1]);
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["id"], channel);
  EXPECT_EQ(adv["channels"][0]["encoding"], "cdr");
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "omgidl");
}

TEST_F(BridgeTest, MessageDataFrameIsOpcodeSubscriptionTimestampPayload) {
  bridge->on_open(1);
  subscribe(1, 0x01020304);
  const std::vector<std::uint8_t> payload{0xaa, 0xbb};
  bridge->publish(channel, 0x1122334455667788ull, payload);
  ASSERT_EQ(sink.frames[1].size(), 1u);
  // Spec: 0x01, uint32 LE subscription id, uint64 LE timestamp, payload.
  const std::vector<std::uint8_t> expected{0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66,
                                           0x55, 0x44, 0x33, 0x22, 0x11, 0xaa, 0xbb};
  EXPECT_EQ(sink.frames[1][0], expected);
}

TEST_F(BridgeTest, OnlySubscribersGetMessagesAndUnsubscribeStopsThem) {
  bridge->on_open(1);
  bridge->on_open(2);
  subscribe(1, 7);
  bridge->publish(channel, 1, std::vector<std::uint8_t>{1});
  EXPECT_EQ(sink.frames[1].size(), 1u);
  EXPECT_EQ(sink.frames.count(2), 0u);
  bridge->on_text(1, R"({"op":"unsubscribe","subscriptionIds":[7]})");
  bridge->publish(channel, 2, std::vector<std::uint8_t>{1});
  EXPECT_EQ(sink.frames[1].size(), 1u);
  EXPECT_EQ(bridge->counters().bad_ids, 0u);
}

TEST_F(BridgeTest, BadInputIsCountedAnsweredAndChangesNothing) {
  bridge->on_open(1);
  const std::size_t before = sink.texts[1].size();
  for (const char* bad :
       {"{not json", "[1,2]", R"({"no_op":1})",
        R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":"x"})", R"({"op":"unsubscribe","subscriptionIds":[1.5]})"}) {
    bridge->on_text(1, bad);
  }
  EXPECT_EQ(bridge->counters().malformed, 6u);
  bridge->on_text(1, R"({"op":"getParameters","parameterNames":[]})");
  bridge->on_text(1, R"({"op":"frobnicate"})");
  EXPECT_EQ(bridge->counters().unknown_ops, 2u);
  bridge->on_text(1, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":999}]})");
  bridge->on_text(1, R"({"op":"unsubscribe","subscriptionIds":[42]})");
  EXPECT_EQ(bridge->counters().bad_ids, 2u);
  for (const std::vector<std::uint8_t>& frame :
       std::vector<std::vector<std::uint8_t>>{{}, {0x07, 1, 2}, {0x01, 1}}) {
    bridge->on_binary(1, frame);
  }
  EXPECT_EQ(bridge->counters().malformed, 9u);
  // Every bad message was answered with an error or warning status, and nothing got subscribed.
  ASSERT_EQ(sink.texts[1].size(), before + 13);
  for (std::size_t i = before; i < sink.texts[1].size(); ++i) {
    const json s = json::parse(sink.texts[1][i]);
    EXPECT_EQ(s["op"], "status");
    EXPECT_GE(s["level"].get<int>(), 1);
  }
  bridge->publish(channel, 1, std::vector<std::uint8_t>{1});
  EXPECT_EQ(sink.frames.count(1), 0u);
}

TEST_F(BridgeTest, ASlowClientLosesMessagesAloneAndIsClosedWhenControlCannotFit) {
  bridge->on_open(1);
  bridge->on_open(2);
  subscribe(1, 1);
  subscribe(2, 1);
  sink.queued[1] = 999;  // one byte below the bound: a 2-byte message does not fit
  for (int i = 0; i < 10; ++i) bridge->publish(channel, i, std::vector<std::uint8_t>{1, 2});
  EXPECT_EQ(sink.frames.count(1), 0u);
  EXPECT_EQ(sink.frames[2].size(), 10u);
  EXPECT_EQ(bridge->counters().dropped_slow, 10u);
  EXPECT_EQ(bridge->counters().max_client_drops, 10u);
  EXPECT_EQ(bridge->counters().clients_with_drops, 1u);
  EXPECT_TRUE(sink.closed.empty());
  sink.queued[1] = 4001;  // past four times the bound: a new channel's advertisement closes it
  bridge->add_channel({0, "other", "json", "x", "{}", "jsonschema"});
  EXPECT_EQ(sink.closed, std::vector<ClientId>{1});
  EXPECT_EQ(bridge->counters().closed_slow, 1u);
}

TEST_F(BridgeTest, AClientWithAnEmptyQueueGetsAMessageLargerThanTheBound) {
  bridge->on_open(1);
  subscribe(1, 1);
  const std::vector<std::uint8_t> big(5000, 7);  // five times max_queued_bytes
  bridge->publish(channel, 1, big);
  ASSERT_EQ(sink.frames[1].size(), 1u);
  EXPECT_EQ(sink.frames[1][0].size(), 13 + big.size());
  sink.queued[1] = 1;  // anything queued: the same message would overfill it
  bridge->publish(channel, 2, big);
  EXPECT_EQ(sink.frames[1].size(), 1u);
  EXPECT_EQ(bridge->counters().dropped_slow, 1u);
}

TEST_F(BridgeTest, ALatchedChannelGetsTheRoomOfControlMessages) {
  const std::uint32_t status = bridge->add_channel({0, "ntvarm/controller_status", "cdr", "x", "", "omgidl"});
  bridge->set_latched(status);
  bridge->on_open(1);
  subscribe(1, 1);
  bridge->on_text(1,
                  json{{"op", "subscribe"}, {"subscriptions", {{{"id", 2}, {"channelId", status}}}}}.dump());
  sink.queued[1] = 2000;  // past the data bound (1000), within four times it
  bridge->publish(channel, 1, std::vector<std::uint8_t>{1});
  bridge->publish(status, 1, std::vector<std::uint8_t>{2});
  ASSERT_EQ(sink.frames[1].size(), 1u);
  EXPECT_EQ(sink.frames[1][0].back(), 2);
  sink.queued[1] = 4000;
  bridge->publish(status, 2, std::vector<std::uint8_t>{3});
  EXPECT_EQ(sink.frames[1].size(), 1u);
  EXPECT_EQ(bridge->counters().dropped_slow, 2u);
}

TEST_F(BridgeTest, StatusToAllAndMetadataForLaterClients) {
  bridge->on_open(1);
  bridge->on_open(2);
  bridge->set_metadata("run_id", "r7");
  bridge->send_status_all(StatusLevel::info, "watching run r7");
  EXPECT_EQ(sink.last(1)["message"], "watching run r7");
  EXPECT_EQ(sink.last(2)["level"], 0);
  EXPECT_EQ(json::parse(sink.texts[1][0])["metadata"].count("run_id"), 0u);
  bridge->on_open(3);
  EXPECT_EQ(json::parse(sink.texts[3][0])["metadata"]["run_id"], "r7");
}

TEST_F(BridgeTest, ClientPublishGoesOnlyThroughAnAdvertisedAllowedChannel) {
  bridge->on_open(1);
  bridge->on_text(
      1,
      R"({"op":"advertise","channels":[{"id":5,"topic":"ntvarm/joint_command","encoding":"cdr","schemaName":"x"},
                                                   {"id":6,"topic":"ntvarm/controller_select","encoding":"protobuf"},
                                                   {"id":7,"topic":"ntvarm/controller_select","encoding":"json"}]})");
  EXPECT_EQ(bridge->counters().refused_publishes, 2u);
  const auto send = [&](std::uint32_t id, const std::string& body) {
    std::vector<std::uint8_t> f{0x01, static_cast<std::uint8_t>(id), 0, 0, 0};
    f.insert(f.end(), body.begin(), body.end());
    bridge->on_binary(1, f);
  };
  send(5, "x");  // refused at advertise: unknown to the session
  EXPECT_EQ(bridge->counters().bad_ids, 1u);
  send(7, R"({"controller":"pd"})");
  ASSERT_EQ(published.size(), 1u);
  EXPECT_EQ(published[0].topic, "ntvarm/controller_select");
  EXPECT_EQ(published[0].payload, R"({"controller":"pd"})");
  send(7, "bad");
  EXPECT_EQ(bridge->counters().refused_publishes, 3u);
  EXPECT_EQ(sink.last(1)["level"], 2);
  bridge->on_text(1, R"({"op":"unadvertise","channelIds":[7]})");
  send(7, "x");
  EXPECT_EQ(published.size(), 2u);  // "bad" was handed over (and refused); nothing after the unadvertise
}

TEST_F(BridgeTest, LatchedChannelSendsItsLastMessageToANewSubscriber) {
  bridge->set_latched(channel);
  bridge->publish(channel, 5, std::vector<std::uint8_t>{9});
  bridge->publish(channel, 6, std::vector<std::uint8_t>{10});
  bridge->on_open(3);
  subscribe(3, 2);
  ASSERT_EQ(sink.frames[3].size(), 1u);
  EXPECT_EQ(sink.frames[3][0].back(), 10);
  EXPECT_EQ(sink.frames[3][0][5], 6);  // its timestamp
}

}  // namespace
}  // namespace ntvarm::viz
