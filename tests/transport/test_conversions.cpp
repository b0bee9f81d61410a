// Eigen <-> bounded sequence and string<N> conversions reject what a node must not send or trust.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

// Runs fn, expects std::invalid_argument, and returns its message.
template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return {};
}

TEST(SequenceConversion, RoundTripUpToTheBound) {
  Sample<msg::JointState> s;
  for (int n : {0, 1, 2, 16}) {
    const Eigen::VectorXd v = testing::pattern(n, 0.5);
    assign_joints(s->q, v, "q");
    EXPECT_EQ(s->q._length, static_cast<std::uint32_t>(n));
    EXPECT_EQ(joints_to_vector(s->q, "q"), v);
    EXPECT_EQ(check_sequence(s->q, msg::kMaxJoints, static_cast<std::size_t>(n)), SequenceProblem::none);
  }
}

TEST(SequenceConversion, TooLongIsRejectedAndLeavesTheSequenceUnchanged) {
  Sample<msg::JointState> s;
  assign_joints(s->q, testing::pattern(3, 1.0), "q");
  const std::string what = error_of([&] { assign_joints(s->q, Eigen::VectorXd::Zero(17), "JointState.q"); });
  EXPECT_NE(what.find("JointState.q"), std::string::npos) << what;
  EXPECT_NE(what.find("17"), std::string::npos) << what;
  EXPECT_NE(what.find("bound of 16"), std::string::npos) << what;
  EXPECT_EQ(joints_to_vector(s->q, "q"), testing::pattern(3, 1.0));
  // 160 is the parameter bound, 161 is over it.
  EXPECT_NO_THROW(assign_parameters(s->q, Eigen::VectorXd::Ones(160), "p"));
  EXPECT_THROW(assign_parameters(s->q, Eigen::VectorXd::Ones(161), "p"), std::invalid_argument);
}

TEST(SequenceConversion, NonFiniteIsRejectedNamingTheElement) {
  Sample<msg::JointCommand> c;
  Eigen::VectorXd tau = Eigen::VectorXd::Ones(6);
  tau[4] = std::numeric_limits<double>::quiet_NaN();
  const std::string what = error_of([&] { assign_joints(c->tau, tau, "JointCommand.tau"); });
  EXPECT_NE(what.find("JointCommand.tau"), std::string::npos) << what;
  EXPECT_NE(what.find("element 4"), std::string::npos) << what;
  tau[4] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(assign_joints(c->tau, tau, "tau"), std::invalid_argument);
}

TEST(SequenceConversion, ReceivedSequencesAreChecked) {
  // Build the sequences by hand, as a faulty sender would.
  double nan_data[3] = {0.0, std::nan(""), 1.0};
  dds_sequence_double with_nan{3, 3, nan_data, false};
  EXPECT_EQ(check_sequence(with_nan, msg::kMaxJoints), SequenceProblem::not_finite);
  EXPECT_NE(error_of([&] { joints_to_vector(with_nan, "tau"); }).find("element 1"), std::string::npos);

  double data[20] = {};
  dds_sequence_double too_long{20, 20, data, false};
  EXPECT_EQ(check_sequence(too_long, msg::kMaxJoints), SequenceProblem::exceeds_bound);
  EXPECT_THROW(joints_to_vector(too_long, "q"), std::invalid_argument);

  dds_sequence_double two{20, 2, data, false};
  EXPECT_EQ(check_sequence(two, msg::kMaxJoints, 6), SequenceProblem::wrong_size);
  const std::string what = error_of([&] { joints_to_vector(two, "JointCommand.tau", 6); });
  EXPECT_NE(what.find("has 2 elements, expected 6"), std::string::npos) << what;

  dds_sequence_double empty{};
  EXPECT_EQ(joints_to_vector(empty, "q").size(), 0);
}

TEST(SequenceConversion, CallerOwnedBufferIsNeverWrittenOrFreed) {
  double mine[4] = {9, 9, 9, 9};
  msg::JointState raw{};
  raw.q = dds_sequence_double{4, 4, mine, false};
  {
    Sample<msg::JointState> s(raw);  // deep copy: the sample owns its own buffer
    assign_joints(s->q, testing::pattern(2, 0.0), "q");
    EXPECT_NE(s->q._buffer, mine);
  }
  assign_joints(raw.q, testing::pattern(2, 0.0), "q");
  EXPECT_NE(raw.q._buffer, mine);
  EXPECT_EQ(mine[0], 9.0);
  EXPECT_EQ(mine[1], 9.0);
  dds_free(raw.q._buffer);
}

TEST(SequenceConversion, WritingAnOverlongSequenceFailsInDds) {
  Participant participant = testing::make_participant();
  Topic<msg::JointCommand> topic(participant, testing::unique_topic("overlong"));
  Writer<msg::JointCommand> writer(participant, topic);
  double data[17] = {};
  msg::JointCommand raw{};
  raw.tau = dds_sequence_double{17, 17, data, false};
  EXPECT_THROW(writer.write(raw), DdsError);
  EXPECT_THROW(serialize(raw), std::invalid_argument);
}

TEST(BoundedString, AssignAndRead) {
  msg::JointCommand c{};
  assign_string(c.source, std::string(32, 'x'), "source");  // string<32>: 32 characters fit
  EXPECT_EQ(to_string_view(c.source), std::string(32, 'x'));
  assign_string(c.source, "pd", "source");
  EXPECT_EQ(to_string_view(c.source), "pd");
  const std::string what =
      error_of([&] { assign_string(c.source, std::string(33, 'y'), "JointCommand.source"); });
  EXPECT_NE(what.find("JointCommand.source"), std::string::npos) << what;
  EXPECT_NE(what.find("bound of 32"), std::string::npos) << what;
  EXPECT_EQ(to_string_view(c.source), "pd");
  EXPECT_THROW(assign_string(c.source, std::string_view("a\0b", 3), "source"), std::invalid_argument);
}

TEST(SampleOwnership, CopiesAreDeepAndMovesSteal) {
  Sample<msg::ParameterEstimate> a;
  testing::fill(*a, 1);
  Sample<msg::ParameterEstimate> b = a;
  ASSERT_NE(b->parameters._buffer, a->parameters._buffer);
  b->parameters._buffer[0] = -100.0;
  EXPECT_EQ(a->parameters._buffer[0], testing::pattern(160, 0.5)[0]);
  EXPECT_EQ(serialize(*Sample<msg::ParameterEstimate>(a)), serialize(*a));

  const double* buffer = a->parameters._buffer;
  Sample<msg::ParameterEstimate> c = std::move(a);
  EXPECT_EQ(c->parameters._buffer, buffer);
  EXPECT_EQ(a->parameters._buffer, nullptr);  // NOLINT(bugprone-use-after-move): moved-from is defined empty
  b = c;
  EXPECT_EQ(serialize(*b), serialize(*c));
}

template <class T>
class SampleCopy : public ::testing::Test {};

using AllMessages = ::testing::Types<msg::JointState, msg::JointCommand, msg::Reference,
                                     msg::ParameterEstimate, msg::ControllerSelect, msg::ControllerStatus,
                                     msg::PlantEvent, msg::PlantStatus, msg::NodeStatus, msg::SimControl>;
TYPED_TEST_SUITE(SampleCopy, AllMessages);

// Whichever way a type is copied (member by member for plain types, through CDR for the others), the copy
// serializes to the same bytes, also when it overwrites a sample that held other values.
TYPED_TEST(SampleCopy, CopyHasTheSameBytesAsTheOriginal) {
  using T = TypeParam;
  Sample<T> a;
  testing::fill(*a, 3);
  ASSERT_NE(serialize(*a), serialize(T{}));  // fill() set members away from their zero defaults
  const Sample<T> b(a);
  EXPECT_EQ(serialize(*b), serialize(*a));
  Sample<T> c;
  testing::fill(*c, 1);
  c = a;
  EXPECT_EQ(serialize(*c), serialize(*a));
  c = Sample<T>();
  EXPECT_EQ(serialize(*c), serialize(T{}));
}

TEST(SampleOwnership, JointStateAndCommandCopiesOwnTheirSequences) {
  Sample<msg::JointState> s;
  testing::fill(*s, 2);
  Sample<msg::JointState> t = s;
  for (auto [from, to] :
       {std::pair{&s->q, &t->q}, {&s->qd, &t->qd}, {&s->q_true, &t->q_true}, {&s->qd_true, &t->qd_true}}) {
    ASSERT_GT(from->_length, 0u);
    ASSERT_EQ(to->_length, from->_length);
    ASSERT_NE(to->_buffer, from->_buffer);
    const double before = from->_buffer[0];
    to->_buffer[0] = before + 1.0;
    EXPECT_EQ(from->_buffer[0], before);
  }
  Sample<msg::JointCommand> c;
  testing::fill(*c, 2);
  const Sample<msg::JointCommand> d = c;
  ASSERT_GT(c->tau._length, 0u);
  EXPECT_NE(d->tau._buffer, c->tau._buffer);
  EXPECT_EQ(to_string_view(d->source), to_string_view(c->source));
}

}  // namespace
}  // namespace ntvarm::transport
