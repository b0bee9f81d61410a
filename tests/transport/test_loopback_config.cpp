// The loopback configuration is accepted by Cyclone DDS, domain creation errors are reported, and the test
// domain id follows NTVARM_DOMAIN_ID.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>

#include "../support/matched_endpoints.hpp"
#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

TEST(LoopbackConfig, NamesLoopbackOnlySettings) {
  const std::string xml = loopback_config(12);
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>11</MaxAutoParticipantIndex>"), std::string::npos);
  EXPECT_THROW(loopback_config(0), std::invalid_argument);
}

TEST(LoopbackConfig, FixedParticipantIndex) {
  EXPECT_NE(loopback_config().find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(loopback_config(12, 7).find("<ParticipantIndex>7</ParticipantIndex>"), std::string::npos);
  EXPECT_THROW(loopback_config(12, 12), std::invalid_argument);
  EXPECT_THROW(loopback_config(12, -1), std::invalid_argument);
}

// An observer binds the ports of index kLoopbackParticipants - 2 (the highest that discovery probes); a node
// participant those of the lowest free index.
TEST(LoopbackConfig, ObserverTakesTheHighestProbedIndex) {
  const auto id = static_cast<std::uint32_t>(test_domain_id());
  const int top = kLoopbackParticipants - 2;
  ASSERT_TRUE(udp_port_free(loopback_discovery_port(id, top)));
  {
    const Participant observer = node_participant(id, true, {}, as_observer({}));
    EXPECT_FALSE(udp_port_free(loopback_discovery_port(id, top)));
    EXPECT_FALSE(udp_port_free(loopback_discovery_port(id, top) + 1));
    EXPECT_TRUE(udp_port_free(loopback_discovery_port(id, top - 1)));
    EXPECT_TRUE(udp_port_free(loopback_discovery_port(id, top + 1)));
  }
  EXPECT_TRUE(udp_port_free(loopback_discovery_port(id, top)));  // released with the participant
  const Participant node = node_participant(id, true, {}, {});
  EXPECT_FALSE(udp_port_free(loopback_discovery_port(id, 0)));
  EXPECT_TRUE(udp_port_free(loopback_discovery_port(id, top)));
}

TEST(LoopbackConfig, TwelveParticipantsFitOnOneDomain) {
  // Twelve participants in one process take twelve participant indices, as twelve node processes would.
  const Domain domain(static_cast<std::uint32_t>(test_domain_id()), loopback_config(12));
  std::vector<Participant> participants;
  for (int i = 0; i < 12; ++i) participants.emplace_back(domain);
  Topic<msg::NodeStatus> topic(participants.front(), testing::unique_topic("twelve"));
  Writer<msg::NodeStatus> writer(participants.front(), topic);
  Topic<msg::NodeStatus> last_topic(participants.back(), testing::unique_topic("twelve"));
  Reader<msg::NodeStatus> reader(participants.back(), last_topic);
  EXPECT_TRUE(ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(3)));
}

TEST(LoopbackConfig, DomainErrorsAreReported) {
  const auto id = static_cast<std::uint32_t>(test_domain_id());
  EXPECT_THROW(Participant(id,
                           "<CycloneDDS><Domain><General><NoSuchSetting>1</NoSuchSetting></General>"
                           "</Domain></CycloneDDS>"),
               DdsError);
  const Domain domain(id, loopback_config());
  try {
    Participant again(id, loopback_config());
    FAIL() << "a second configuration of the same domain must be refused";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("create_domain"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Participant{domain});
}

TEST(TestDomainId, FollowsTheEnvironment) {
  const char* saved = std::getenv("NTVARM_DOMAIN_ID");
  const std::string restore = saved ? saved : "";
  setenv("NTVARM_DOMAIN_ID", "17", 1);
  EXPECT_EQ(test_domain_id(), 17);
  EXPECT_EQ(test_domain_id(2), (17 + 2 * 37) % 231);  // other slots: fixed offsets from it
  setenv("NTVARM_DOMAIN_ID", "231", 1);
  EXPECT_THROW(test_domain_id(), std::invalid_argument);
  setenv("NTVARM_DOMAIN_ID", "12x", 1);
  EXPECT_THROW(test_domain_id(), std::invalid_argument);
  unsetenv("NTVARM_DOMAIN_ID");
  const int id = test_domain_id();
  EXPECT_GE(id, 1);
  EXPECT_LE(id, 230);
  EXPECT_EQ(test_domain_id(), id);  // a slot keeps its domain
  if (saved) setenv("NTVARM_DOMAIN_ID", restore.c_str(), 1);
}

TEST(TestDomainId, EachSlotHoldsADomainNoOtherProcessCanTake) {
  const char* saved = std::getenv("NTVARM_DOMAIN_ID");
  const std::string restore = saved ? saved : "";
  unsetenv("NTVARM_DOMAIN_ID");
  const int a = test_domain_id(5);
  const int b = test_domain_id(6);
  EXPECT_NE(a, b);
  EXPECT_EQ(test_domain_id(5), a);
  // The lock is an flock on the domain's file: another open file description (what another process would
  // have) cannot take it while this process lives.
  const char* tmp = std::getenv("TMPDIR");
  const std::string path =
      std::string(tmp && *tmp ? tmp : "/tmp") + "/ntvarm-test-domains/" + std::to_string(a) + ".lock";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0) << path;
  EXPECT_NE(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(errno, EWOULDBLOCK);
  ::close(fd);
  if (saved) setenv("NTVARM_DOMAIN_ID", restore.c_str(), 1);
}

}  // namespace
}  // namespace ntvarm::transport
