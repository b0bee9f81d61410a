// delivery_report: what the nodes published against what the recorder recorded, judged on reliable keep-all
// topics only.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ntvarm/launch/delivery.hpp"

namespace ntvarm::launch {
namespace {

using nlohmann::json;

// A writer's QoS as the recorder's summary gives it (its channel metadata).
json qos(const char* reliability, const char* history, const char* durability = "volatile",
         const char* depth = "1") {
  return {{"reliability", reliability},
          {"history", history},
          {"depth", depth},
          {"durability", durability},
          {"partitions", ""}};
}

json recorder(const json& topics, const json& writer_qos) {
  return {{"messages", 0}, {"topics", topics}, {"writer_qos", writer_qos}};
}

TEST(Delivery, EqualCountsOnReliableKeepAllTopicsLoseNothing) {
  const std::map<std::string, json> nodes = {
      {"plant", {{"published", {{"ntvarm/joint_state", 1001}, {"ntvarm/plant_status", 11}}}}},
      {"controller", {{"published", {{"ntvarm/joint_command", 1001}}}}}};
  const json r =
      recorder({{"ntvarm/joint_state", 1001}, {"ntvarm/joint_command", 1001}, {"ntvarm/plant_status", 3}},
               {{"ntvarm/joint_state", {qos("reliable", "keep_all")}},
                {"ntvarm/joint_command", {qos("reliable", "keep_all")}},
                {"ntvarm/plant_status", {qos("reliable", "keep_last", "transient_local")}}});
  const json d = delivery_report(nodes, r);
  EXPECT_TRUE(d["complete"].get<bool>());
  EXPECT_EQ(d["judged_topics"], 2);
  EXPECT_EQ(d["lost"], 0);
  EXPECT_EQ(d["extra"], 0);
  // Keep-last 1: a status replaced before the recorder read it is no loss; listed, not judged.
  EXPECT_FALSE(d["topics"]["ntvarm/plant_status"]["judged"].get<bool>());
  EXPECT_EQ(d["topics"]["ntvarm/plant_status"]["published"], 11);
  EXPECT_EQ(d["topics"]["ntvarm/plant_status"]["recorded"], 3);
}

TEST(Delivery, AShortfallOnAReliableTopicIsCountedAsLost) {
  const std::map<std::string, json> nodes = {{"plant", {{"published", {{"ntvarm/joint_state", 1001}}}}},
                                             {"wire", {{"published", {{"ntvarm/joint_state", 0}}}}}};
  const json r =
      recorder({{"ntvarm/joint_state", 998}}, {{"ntvarm/joint_state", {qos("reliable", "keep_all")}}});
  const json d = delivery_report(nodes, r);
  EXPECT_EQ(d["lost"], 3);
  EXPECT_EQ(d["topics"]["ntvarm/joint_state"]["lost"], 3);
  EXPECT_EQ(d["topics"]["ntvarm/joint_state"]["published"], 1001);  // both writers added
}

TEST(Delivery, MoreRecordedThanPublishedIsReportedAsExtra) {
  const std::map<std::string, json> nodes = {{"controller", {{"published", {{"ntvarm/joint_command", 10}}}}}};
  const json r =
      recorder({{"ntvarm/joint_command", 14}}, {{"ntvarm/joint_command", {qos("reliable", "keep_all")}}});
  const json d = delivery_report(nodes, r);
  EXPECT_EQ(d["lost"], 0);
  EXPECT_EQ(d["extra"], 4);  // a writer no summary covers (a rogue, a killed incarnation)
}

TEST(Delivery, ATopicWithOneBestEffortWriterIsNotJudged) {
  const std::map<std::string, json> nodes = {{"controller", {{"published", {{"ntvarm/joint_command", 10}}}}}};
  const json r =
      recorder({{"ntvarm/joint_command", 7}},
               {{"ntvarm/joint_command", {qos("best_effort", "keep_last"), qos("reliable", "keep_all")}}});
  const json d = delivery_report(nodes, r);
  EXPECT_EQ(d["judged_topics"], 0);
  EXPECT_EQ(d["lost"], 0);
  EXPECT_FALSE(d["topics"]["ntvarm/joint_command"]["judged"].get<bool>());
}

TEST(Delivery, ATopicTheRecorderSawNoWriterOfIsNotJudged) {
  const std::map<std::string, json> nodes = {{"plant", {{"published", {{"ntvarm/joint_state", 50}}}}}};
  const json d = delivery_report(nodes, recorder(json::object(), json::object()));
  EXPECT_EQ(d["judged_topics"], 0);
  EXPECT_EQ(d["topics"]["ntvarm/joint_state"]["recorded"], 0);
}

TEST(Delivery, MissingOrMalformedSummariesMakeTheReportIncomplete) {
  const std::map<std::string, json> nodes = {{"plant", nullptr},
                                             {"controller", {{"published", "not an object"}}},
                                             {"estimator", {{"published", {{"x", -3}}}}}};
  const json d = delivery_report(nodes, nullptr);
  EXPECT_FALSE(d["complete"].get<bool>());
  EXPECT_EQ(d["missing_summaries"], json({"plant", "recorder"}));
  EXPECT_EQ(d["topics"]["x"]["published"], 0);  // a negative count is no count
}

TEST(Delivery, OnlyReliableKeepAllQosAndLoopStreamsAreLossless) {
  EXPECT_TRUE(lossless_qos(qos("reliable", "keep_all")));
  EXPECT_TRUE(lossless_qos(qos("reliable", "keep_all", "transient_local")));
  EXPECT_FALSE(lossless_qos(qos("reliable", "keep_last")));
  EXPECT_TRUE(lossless_qos(qos("reliable", "keep_last", "volatile", "64")));  // QosProfile::never_blocking
  EXPECT_FALSE(lossless_qos(qos("reliable", "keep_last", "volatile", "63")));
  EXPECT_FALSE(lossless_qos(qos("reliable", "keep_last", "transient_local", "64")));  // status: latched
  EXPECT_FALSE(lossless_qos(qos("best_effort", "keep_last", "volatile", "64")));
  EXPECT_TRUE(lossless_qos(qos("reliable", "keep_last", "volatile", "99999999999")));
  EXPECT_FALSE(lossless_qos(qos("reliable", "keep_last", "volatile", "-64")));
  EXPECT_FALSE(lossless_qos(qos("best_effort", "keep_all")));
  EXPECT_FALSE(lossless_qos(json::object()));
  EXPECT_FALSE(lossless_qos("reliable keep_all volatile"));  // not a metadata object
}

}  // namespace
}  // namespace ntvarm::launch
