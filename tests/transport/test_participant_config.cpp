// ParticipantConfig from YAML: every key, every error named.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <string>

#include "test_util.h"

namespace hil::transport::test {
namespace {

Problems problems_of(const std::string& yaml) {
  Problems p;
  (void)ParticipantConfig::parse(YAML::Load(yaml), p, "participant.");
  return p;
}

bool has_key(const Problems& p, const std::string& key) {
  return std::any_of(p.begin(), p.end(), [&](const Problem& e) { return e.key == key; });
}

const std::string kProfiles = std::string(HIL_SOURCE_DIR) + "/deploy/profiles/";

TEST(ParticipantConfig, EveryKeyParsed) {
  const ParticipantConfig c = ParticipantConfig::from_yaml_string(R"(
domain_id: 42
name: plant
profiles_file: )" + kProfiles + R"(discovery_server.xml
profile: hil_ds_client
transport: udp
interfaces: [127.0.0.1, 10.0.0.2]
initial_peers: [127.0.0.1, "10.0.0.3:7412"]
initial_peers_range: 12
discovery_servers: ["127.0.0.1:11811", "10.0.0.5:11812"]
properties:
  dds.sec.auth.plugin: builtin.PKI-DH
  dds.sec.access.plugin: builtin.Access-Permissions
)", "rig.yaml");
  EXPECT_EQ(c.domain_id, 42U);
  EXPECT_EQ(c.name, "plant");
  EXPECT_EQ(c.profile, "hil_ds_client");
  EXPECT_EQ(c.transport, TransportKind::udp);
  EXPECT_EQ(c.interfaces, (std::vector<std::string>{"127.0.0.1", "10.0.0.2"}));
  EXPECT_EQ(c.initial_peers, (std::vector<std::string>{"127.0.0.1", "10.0.0.3:7412"}));
  EXPECT_EQ(c.initial_peers_range, 12U);
  EXPECT_EQ(c.discovery_servers, (std::vector<std::string>{"127.0.0.1:11811", "10.0.0.5:11812"}));
  ASSERT_EQ(c.properties.size(), 2U);
  EXPECT_EQ(c.properties[0], (std::pair<std::string, std::string>{"dds.sec.auth.plugin", "builtin.PKI-DH"}));

  const ParticipantConfig s = ParticipantConfig::from_yaml_string("{transport: shm}", "t");
  EXPECT_EQ(s.transport, TransportKind::shm);
  const ParticipantConfig d = ParticipantConfig::from_yaml_string("{transport: default, discovery_servers: 1.2.3.4:5}", "t");
  EXPECT_EQ(d.transport, TransportKind::builtin);
  EXPECT_EQ(d.discovery_servers, std::vector<std::string>{"1.2.3.4:5"});
  const ParticipantConfig none = ParticipantConfig::from_yaml_string("{}", "t");
  EXPECT_FALSE(none.transport.has_value());
  EXPECT_EQ(none.domain_id, 0U);
  EXPECT_EQ(none.name, "hil");
}

TEST(ParticipantConfig, EveryErrorNamed) {
  struct Case {
    std::string yaml;
    const char* key;
  };
  const Case cases[] = {
      {"{domain: 3}", "participant.domain"},
      {"{domain_id: 233}", "participant.domain_id"},
      {"{domain_id: -1}", "participant.domain_id"},
      {"{domain_id: one}", "participant.domain_id"},
      {"{name: ''}", "participant.name"},
      {"{name: [a]}", "participant.name"},
      {"{name: " + std::string(65, 'x') + "}", "participant.name"},
      {"{profile: hil_shm}", "participant.profile"},  // without profiles_file
      {"{profiles_file: /nonexistent/x.xml}", "participant.profiles_file"},
      {"{transport: tcp}", "participant.transport"},
      {"{interfaces: [localhost]}", "participant.interfaces[0]"},
      {"{transport: shm, interfaces: [127.0.0.1]}", "participant.interfaces"},
      {"{interfaces: {a: 1}}", "participant.interfaces"},
      {"{initial_peers: ['127.0.0.1:99999']}", "participant.initial_peers[0]"},
      {"{initial_peers: [[1]]}", "participant.initial_peers[0]"},
      {"{initial_peers_range: 0}", "participant.initial_peers_range"},
      {"{initial_peers_range: 101}", "participant.initial_peers_range"},
      {"{discovery_servers: ['127.0.0.1']}", "participant.discovery_servers[0]"},  // port required
      {"{transport: shm, discovery_servers: ['127.0.0.1:11811']}", "participant.discovery_servers"},
      {"{properties: [a, b]}", "participant.properties"},
      {"{properties: {a: [1]}}", "participant.properties.a"},
  };
  for (const auto& c : cases) {
    const Problems p = problems_of(c.yaml);
    EXPECT_TRUE(has_key(p, c.key)) << c.yaml << " ->\n" << format_problems(p, "t");
    EXPECT_EQ(p.size(), 1U) << c.yaml << " ->\n" << format_problems(p, "t");
  }
  const std::string with_profile = "{profiles_file: " + kProfiles + "shm.xml, profile: hil_shm, interfaces: [127.0.0.1]}";
  EXPECT_TRUE(has_key(problems_of(with_profile), "participant.interfaces"));
  EXPECT_TRUE(has_key(problems_of("[1]"), "participant"));
  EXPECT_THROW((void)ParticipantConfig::from_yaml_string("{domain_id: 300, transport: x}", "rig.yaml"),
               hil::ConfigError);
}

TEST(ParticipantConfig, ConstructorRefusesInvalidConfig) {
  ParticipantConfig c;
  c.domain_id = 500;
  c.name = "";
  try {
    Participant p(c);
    FAIL() << "created";
  } catch (const hil::ConfigError& e) {
    EXPECT_EQ(e.problems().size(), 2U) << e.what();
  }
}

}  // namespace
}  // namespace hil::transport::test
