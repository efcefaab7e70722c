// The IDL text of every type is embedded and retrievable by type name.

#include <gtest/gtest.h>

#include <string>

#include "hil/transport/idl_text.h"
#include "hil/transport/types.h"

namespace hil::transport {
namespace {

template <class T>
void expect_text_for() {
  const std::string name(TopicTraits<T>::type_name);
  const std::string bare = name.substr(std::string("hil_idl::").size());
  const std::string_view text = idl_text_for(name);
  ASSERT_FALSE(text.empty()) << name;
  EXPECT_NE(text.find("struct " + bare), std::string_view::npos) << name;
  EXPECT_NE(text.find("module hil_idl"), std::string_view::npos) << name;
  EXPECT_EQ(idl_text_for(bare), text) << "bare name " << bare;
  // The registered DDS name of the generated type is the same string.
  typename TopicTraits<T>::PubSubType type;
  EXPECT_EQ(type.getName(), name);

  const std::string_view resolved = resolved_idl_text_for(name);
  ASSERT_FALSE(resolved.empty());
  EXPECT_EQ(resolved.find("#include"), std::string_view::npos) << "resolved text still includes: " << name;
  if (bare != "FrameStamp") {
    // FrameStamp's definition comes first, once.
    const auto fs = resolved.find("struct FrameStamp");
    ASSERT_NE(fs, std::string_view::npos) << name;
    EXPECT_LT(fs, resolved.find("struct " + bare)) << name;
    EXPECT_EQ(resolved.find("struct FrameStamp", fs + 1), std::string_view::npos) << name;
  }
}

TEST(IdlText, EveryTopicType) {
  expect_text_for<hil_idl::FrameStamp>();
  expect_text_for<hil_idl::SensorFrame>();
  expect_text_for<hil_idl::PlantState>();
  expect_text_for<hil_idl::PlantTruth>();
  expect_text_for<hil_idl::RoadSample>();
  expect_text_for<hil_idl::ForceDemand>();
  expect_text_for<hil_idl::ValveCommand>();
  expect_text_for<hil_idl::Gains>();
  expect_text_for<hil_idl::RigCommand>();
  expect_text_for<hil_idl::RigStatus>();
  expect_text_for<hil_idl::Health>();
}

TEST(IdlText, SupervisionTypesIncludeProcessState) {
  const auto resolved = resolved_idl_text_for("hil_idl::Health");
  EXPECT_NE(resolved.find("enum ProcessState"), std::string_view::npos);
  EXPECT_LT(resolved.find("enum ProcessState"), resolved.find("struct Health"));
}

TEST(IdlText, UnknownIsEmpty) {
  EXPECT_TRUE(idl_text_for("hil_idl::NoSuchType").empty());
  EXPECT_TRUE(resolved_idl_text_for("").empty());
}

TEST(IdlText, ListsEveryFile) {
  EXPECT_EQ(idl_type_names().size(), 12U);  // 10 topic types + FrameStamp + ProcessState
}

}  // namespace
}  // namespace hil::transport
