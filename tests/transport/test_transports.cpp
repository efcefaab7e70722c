// Transport selection and the XML profiles of deploy/profiles: each one
// creates a participant that communicates; UDP-only really uses no shared
// memory; failures name what failed.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "prerequisite.h"
#include "test_util.h"

extern char** environ;

namespace hil::transport::test {
namespace {

const std::string kProfiles = std::string(HIL_SOURCE_DIR) + "/deploy/profiles/";

/// pub -> sub on `topic`: 20 samples arrive in order with their stamps.
void expect_communicates(Participant& pub, Participant& sub, const std::string& topic) {
  Reader<hil_idl::SensorFrame> r(sub, topic);
  Writer<hil_idl::SensorFrame> w(pub, topic);
  ASSERT_TRUE(w.wait_for_matched(1, kMatchTimeout)) << topic << ": writer never matched";
  ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout)) << topic << ": reader never matched";
  for (std::uint64_t k = 1; k <= 20; ++k) {
    hil_idl::SensorFrame f;
    f.stamp().frame_seq(k);
    f.raw()[3] = static_cast<double>(k) * 0.25;
    ASSERT_TRUE(w.write(f));
    hil_idl::SensorFrame got;
    SampleMeta meta;
    ASSERT_TRUE(r.wait_take(got, meta, kDataTimeout)) << topic << ": sample " << k << " never arrived";
    EXPECT_EQ(got.stamp().frame_seq(), k);
    EXPECT_EQ(got.raw()[3], static_cast<double>(k) * 0.25);
  }
}

class Transport : public DdsTest {};

TEST_F(Transport, UdpOnlyCommunicates) {
  Participant pub(loopback(107, "udp_pub", TransportKind::udp));
  Participant sub(loopback(107, "udp_sub", TransportKind::udp));
  expect_communicates(pub, sub, "hil/sensor_frame");
  // UDP only: no shared-memory transport, no data sharing.
  EXPECT_TRUE(fastdds_shm_files_of_this_process().empty());
  note_shm();
}

TEST_F(Transport, ShmOnlyCommunicates) {
  Participant pub(loopback(108, "shm_pub", TransportKind::shm));
  Participant sub(loopback(108, "shm_sub", TransportKind::shm));
  {
    Reader<hil_idl::SensorFrame> r(sub, "hil/x");
    Writer<hil_idl::SensorFrame> w(pub, "hil/x");
    ASSERT_TRUE(w.wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout));
    note_shm();
    std::cout << "[measured] /dev/shm files of this process with 2 SHM participants, 1 writer, 1 reader:";
    for (const auto& f : fastdds_shm_files_of_this_process()) std::cout << ' ' << f;
    std::cout << "\n";
    EXPECT_FALSE(fastdds_shm_files_of_this_process().empty());
  }
  expect_communicates(pub, sub, "hil/sensor_frame");
  note_shm();
}

class Profiles : public DdsTest {};

TEST_F(Profiles, ShmProfileLoadsAndCommunicates) {
  ParticipantConfig c;
  c.domain_id = 109;
  c.profiles_file = kProfiles + "shm.xml";
  c.profile = "hil_shm";
  c.name = "prof_shm_pub";
  Participant pub(c);
  c.name = "prof_shm_sub";
  Participant sub(c);
  expect_communicates(pub, sub, "hil/sensor_frame");
  // The file's default writer profile (data sharing automatic, 100 ms
  // heartbeats) is in force, and data sharing is really used.
  Writer<hil_idl::Gains> w(pub, "hil/gains");
  Reader<hil_idl::Gains> r(sub, "hil/gains");
  ASSERT_TRUE(w.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout));
  EXPECT_EQ(w.native()->get_qos().data_sharing().kind(), eprosima::fastdds::dds::AUTO);
  EXPECT_EQ(w.native()->get_qos().reliable_writer_qos().times.heartbeatPeriod,
            eprosima::fastrtps::Duration_t(0, 100000000));
  const auto files = fastdds_shm_files_of_this_process();
  EXPECT_TRUE(std::any_of(files.begin(), files.end(),
                          [](const std::string& f) { return f.starts_with("fast_datasharing_"); }));
  note_shm();
}

TEST_F(Profiles, UdpProfilesLoadAndCommunicate) {
  ParticipantConfig c;
  c.domain_id = 110;
  c.profiles_file = kProfiles + "udp.xml";
  c.profile = "hil_udp_loopback";
  c.name = "prof_udp_pub";
  Participant pub(c);
  c.name = "prof_udp_sub";
  Participant sub(c);
  expect_communicates(pub, sub, "hil/sensor_frame");
  EXPECT_TRUE(fastdds_shm_files_of_this_process().empty()) << "udp.xml must not use shared memory";

  note_shm();

  // hil_udp uses every interface: only loaded here (tests stay on loopback).
  namespace dds = eprosima::fastdds::dds;
  dds::DomainParticipantQos qos;
  ASSERT_EQ(dds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile("hil_udp", qos),
            ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1U);
  EXPECT_NE(dynamic_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(qos.transport().user_transports[0].get()),
            nullptr);
  EXPECT_EQ(qos.transport().user_transports[0]->maxInitialPeersRange, 32U);
  EXPECT_EQ(qos.wire_protocol().builtin.initialPeersList.size(), 2U);
}

/// fast-discovery-server on 127.0.0.1:<port>, stopped with SIGINT.
class DiscoveryServerProcess {
 public:
  explicit DiscoveryServerProcess(int port) {
    const std::string port_s = std::to_string(port);
    const char* argv[] = {"fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", port_s.c_str(), nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    ok_ = posix_spawnp(&pid_, "fast-discovery-server", &actions, nullptr, const_cast<char**>(argv), environ) == 0;
    posix_spawn_file_actions_destroy(&actions);
    if (ok_) std::this_thread::sleep_for(500ms);  // let it bind
  }
  ~DiscoveryServerProcess() {
    if (!ok_) return;
    kill(pid_, SIGINT);
    int status = 0;
    for (int i = 0; i < 500 && waitpid(pid_, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(10ms);
    if (waitpid(pid_, &status, WNOHANG) == 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
  }
  bool ok() const { return ok_; }
  bool running() const { return ok_ && kill(pid_, 0) == 0; }

 private:
  pid_t pid_ = -1;
  bool ok_ = false;
};

bool on_path(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string p(path);
  std::size_t start = 0;
  while (start <= p.size()) {
    const auto end = std::min(p.find(':', start), p.size());
    if (std::filesystem::exists(p.substr(start, end - start) + "/" + exe)) return true;
    start = end + 1;
  }
  return false;
}

TEST_F(Profiles, DiscoveryServerClient) {
  // Both profiles of the file load (the server one is only loaded: the
  // test uses fast-discovery-server as the rig does).
  {
    namespace dds = eprosima::fastdds::dds;
    auto* factory = dds::DomainParticipantFactory::get_instance();
    ASSERT_EQ(factory->load_XML_profiles_file(kProfiles + "discovery_server.xml"), ReturnCode_t::RETCODE_OK);
    dds::DomainParticipantQos qos;
    ASSERT_EQ(factory->get_participant_qos_from_profile("hil_ds_server", qos), ReturnCode_t::RETCODE_OK);
    EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
              eprosima::fastrtps::rtps::DiscoveryProtocol_t::SERVER);
    ASSERT_EQ(factory->get_participant_qos_from_profile("hil_ds_client", qos), ReturnCode_t::RETCODE_OK);
    EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
              eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
    EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers.size(), 1U);
  }
  HIL_REQUIRE_PREREQUISITE(on_path("fast-discovery-server"),
                           "fast-discovery-server not on PATH (Debian package fastdds-tools); "
                           "discovery_server.xml only checked for loading");
  const int port = 21811;  // not the default 11811: no clash with a real rig on this host
  DiscoveryServerProcess server(port);
  ASSERT_TRUE(server.running()) << "fast-discovery-server did not start";

  ParticipantConfig c;
  c.domain_id = 111;
  c.profiles_file = kProfiles + "discovery_server.xml";
  c.profile = "hil_ds_client";
  c.discovery_servers = {"127.0.0.1:" + std::to_string(port)};  // the rig config's address wins
  c.name = "ds_pub";
  {
    Participant pub(c);
    c.name = "ds_sub";
    Participant sub(c);
    expect_communicates(pub, sub, "hil/sensor_frame");
    note_shm();
  }
  // Without a reachable server nothing is discovered (proves discovery goes
  // through the server, not multicast).
  c.discovery_servers = {"127.0.0.1:" + std::to_string(port + 1)};
  c.name = "ds_lonely_pub";
  Participant lonely_pub(c);
  c.name = "ds_lonely_sub";
  Participant lonely_sub(c);
  Reader<hil_idl::SensorFrame> r(lonely_sub, "hil/lonely");
  Writer<hil_idl::SensorFrame> w(lonely_pub, "hil/lonely");
  EXPECT_FALSE(w.wait_for_matched(1, 1500ms));
  note_shm();
}

TEST_F(Profiles, BadProfileFailsLoudly) {
  ParticipantConfig c;
  c.domain_id = 112;
  c.name = "bad";
  c.profiles_file = kProfiles + "shm.xml";
  c.profile = "no_such_profile";
  try {
    Participant p(c);
    FAIL() << "created";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_profile"), std::string::npos) << what;
    EXPECT_NE(what.find("'bad'"), std::string::npos) << what;
  }

  const auto broken = std::filesystem::temp_directory_path() / ("hil_broken_" + std::to_string(getpid()) + ".xml");
  std::ofstream(broken) << "<dds><profiles><participant profile_name=\"x\"><rtps><name>";
  c.profiles_file = broken.string();
  c.profile = "x";
  try {
    Participant p(c);
    FAIL() << "created";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(broken.string()), std::string::npos) << e.what();
  }
  std::filesystem::remove(broken);
}

}  // namespace
}  // namespace hil::transport::test
