// The IDL text compiled into the library is the message definition file itself, for every type.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ntvarm/msg/idl_text.hpp"
#include "ntvarm/msg/messages.hpp"

namespace ntvarm::msg {
namespace {

TEST(IdlText, IsTheSourceFile) {
  std::ifstream file(NTVARM_IDL_FILE);
  ASSERT_TRUE(file) << NTVARM_IDL_FILE;
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(idl_text(), text.str());
}

TEST(IdlText, DefinesEveryTopicType) {
  ASSERT_EQ(type_names().size(), 12u);
  for (const std::string_view name : type_names()) {
    const std::string_view short_name = name.substr(name.rfind(':') + 1);
    EXPECT_NE(idl_text().find("struct " + std::string(short_name) + " {"), std::string_view::npos) << name;
    EXPECT_EQ(idl_text_for(name), idl_text());
    EXPECT_EQ(idl_text_for(short_name), idl_text());
  }
}

TEST(IdlText, TypeNamesMatchTheDescriptors) {
  EXPECT_EQ(MessageTraits<JointState>::type_name, MessageTraits<JointState>::descriptor().m_typename);
  EXPECT_EQ(MessageTraits<SimControl>::type_name, MessageTraits<SimControl>::descriptor().m_typename);
  EXPECT_EQ(MessageTraits<ParameterEstimate>::type_name,
            MessageTraits<ParameterEstimate>::descriptor().m_typename);
}

TEST(IdlText, UnknownTypeIsAnError) {
  try {
    idl_text_for("ntvarm::msg::Nonexistent");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Nonexistent"), std::string::npos);
  }
  EXPECT_THROW(idl_text_for("PlantEventKind"), std::invalid_argument);  // an enum, not a topic type
}

}  // namespace
}  // namespace ntvarm::msg
