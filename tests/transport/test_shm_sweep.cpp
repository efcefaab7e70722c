// ShmSweep: what is removed after killed processes and what is never touched,
// on a scratch directory that stands in for /dev/shm (file names as Fast DDS
// 2.9.1 makes them). The expectations are the rules of shm_sweep.h, checked
// file by file: a family goes whole or not at all, a family some live process
// holds open stays, another domain's ports stay, files older than the sweep's
// snapshot stay unless a noted process used them.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "hil/transport/shm_sweep.h"

namespace {

namespace fs = std::filesystem;
using hil::transport::ShmSweep;

class ShmSweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hil_test_shm_sweep_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (holder_ > 0) {
      ::kill(holder_, SIGKILL);
      ::waitpid(holder_, nullptr, 0);
    }
    fs::remove_all(dir_);
  }
  void touch(const std::string& name) const { std::ofstream(dir_ / name) << "x"; }
  bool exists(const std::string& name) const { return fs::exists(dir_ / name); }
  /// A child that holds `name` open until killed, as a live Fast DDS process holds its `_el` file.
  void hold_open(const std::string& name) {
    const std::string path = (dir_ / name).string();
    holder_ = ::fork();
    if (holder_ == 0) {
      const int fd = ::open(path.c_str(), O_RDONLY);
      if (fd < 0) ::_exit(1);
      ::pause();
      ::_exit(0);
    }
    // Until the child's descriptor shows in /proc.
    for (int i = 0; i < 500 && ShmSweep::used_by(holder_, dir_.string()).count(name) == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_EQ(ShmSweep::used_by(holder_, dir_.string()).count(name), 1U);
  }

  fs::path dir_;
  pid_t holder_ = -1;
};

TEST(ShmSweepNames, FamilyAndPort) {
  EXPECT_EQ(ShmSweep::family_of("sem.fastrtps_port7410_mutex"), "fastrtps_port7410");
  EXPECT_EQ(ShmSweep::family_of("fastrtps_port7410_el"), "fastrtps_port7410");
  EXPECT_EQ(ShmSweep::family_of("fastrtps_5f9c49a2cff5208f_el"), "fastrtps_5f9c49a2cff5208f");
  EXPECT_EQ(ShmSweep::family_of("fastrtps_5f9c49a2cff5208f_sl"), "fastrtps_5f9c49a2cff5208f");
  EXPECT_EQ(ShmSweep::family_of("fastrtps_5f9c49a2cff5208f"), "fastrtps_5f9c49a2cff5208f");
  EXPECT_EQ(ShmSweep::port_of_family("fastrtps_port7410"), 7410);
  EXPECT_EQ(ShmSweep::port_of_family("fastrtps_port"), -1);
  EXPECT_EQ(ShmSweep::port_of_family("fastrtps_port74a0"), -1);
  EXPECT_EQ(ShmSweep::port_of_family("fastrtps_5f9c49a2cff5208f"), -1);
}

TEST_F(ShmSweepTest, NewFilesOfTheDomainGoWholeFamiliesOthersStay) {
  touch("fastrtps_port7660");  // domain 1's port, older than the sweep: never ours
  touch("fastrtps_aaaa");      // an older segment nobody noted
  ShmSweep sweep(/*domain=*/3, dir_.string());
  const long base = 7400 + 250 * 3;
  const std::string mine = "fastrtps_port" + std::to_string(base + 10);
  const std::string other = "fastrtps_port" + std::to_string(base + 250 + 10);  // domain 4
  touch(mine);
  touch("sem." + mine + "_mutex");
  touch(other);
  touch("sem." + other + "_mutex");
  touch("fastrtps_bbbb");  // a fresh segment of a killed process
  touch("fastrtps_bbbb_el");
  touch("unrelated_file");

  const auto removed = sweep.sweep();
  const std::set<std::string> got(removed.begin(), removed.end());
  const std::set<std::string> want{mine, "sem." + mine + "_mutex", "fastrtps_bbbb", "fastrtps_bbbb_el"};
  EXPECT_EQ(got, want);
  EXPECT_TRUE(exists(other)) << "another domain's port is never touched";
  EXPECT_TRUE(exists("sem." + other + "_mutex"));
  EXPECT_TRUE(exists("fastrtps_port7660"));
  EXPECT_TRUE(exists("fastrtps_aaaa")) << "older than the snapshot and used by no noted process";
  EXPECT_TRUE(exists("unrelated_file"));
}

TEST_F(ShmSweepTest, AFamilyAProcessHoldsOpenStaysWhole) {
  ShmSweep sweep(0, dir_.string());
  touch("fastrtps_cccc");
  touch("fastrtps_cccc_el");
  touch("fastrtps_port7410");
  touch("sem.fastrtps_port7410_mutex");
  hold_open("fastrtps_cccc_el");
  const auto removed = sweep.sweep();
  const std::set<std::string> got(removed.begin(), removed.end());
  EXPECT_EQ(got, (std::set<std::string>{"fastrtps_port7410", "sem.fastrtps_port7410_mutex"}));
  EXPECT_TRUE(exists("fastrtps_cccc")) << "its _el is held open by a live process";
  EXPECT_TRUE(exists("fastrtps_cccc_el"));
}

TEST_F(ShmSweepTest, NotedProcessFamiliesGoEvenWhenOlderThanTheSnapshot) {
  // A process that used a semaphore's port family: the semaphore is mapped
  // only while a port opens or closes, so only the family ties it to the process.
  touch("fastrtps_port7412");
  touch("sem.fastrtps_port7412_mutex");
  touch("fastrtps_port7414");  // older, nobody noted it: stays
  ShmSweep sweep(5, dir_.string());  // another domain: only what was noted counts
  hold_open("fastrtps_port7412");
  sweep.note_process(holder_);
  EXPECT_EQ(sweep.left_by_children(), (std::vector<std::string>{"fastrtps_port7412", "sem.fastrtps_port7412_mutex"}));
  ::kill(holder_, SIGKILL);
  ::waitpid(holder_, nullptr, 0);
  holder_ = -1;
  const auto removed = sweep.sweep();
  const std::set<std::string> got(removed.begin(), removed.end());
  EXPECT_EQ(got, (std::set<std::string>{"fastrtps_port7412", "sem.fastrtps_port7412_mutex"}));
  EXPECT_TRUE(sweep.left_by_children().empty());
  EXPECT_TRUE(exists("fastrtps_port7414"));
}

}  // namespace

namespace {

// A process that ends without deleting its participants removes exactly the
// families whose `_el` it holds open (its own segments and ports), never one
// it only maps or another process owns.
TEST_F(ShmSweepTest, RemoveOwnFamiliesTakesOnlyTheFamiliesWhoseLockThisProcessHolds) {
  for (const char* f : {"fastrtps_port7413", "fastrtps_port7413_el", "sem.fastrtps_port7413_mutex", "fastrtps_abcd",
                        "fastrtps_abcd_el", "fastrtps_abcd_sl", "fastrtps_port7415", "fastrtps_port7415_el",
                        "sem.fastrtps_port7415_mutex", "fastrtps_other", "fastrtps_other_el"}) {
    touch(f);
  }
  const int own_port = ::open((dir_ / "fastrtps_port7413_el").c_str(), O_RDONLY);
  const int own_segment = ::open((dir_ / "fastrtps_abcd_el").c_str(), O_RDONLY);
  const int mapped_only = ::open((dir_ / "fastrtps_port7415").c_str(), O_RDONLY);  // a peer's port we send to
  ASSERT_GE(own_port, 0);
  ASSERT_GE(own_segment, 0);
  ASSERT_GE(mapped_only, 0);
  hold_open("fastrtps_other_el");  // another process's family
  const auto removed = ShmSweep::remove_own_families(dir_.string());
  ::close(own_port);
  ::close(own_segment);
  ::close(mapped_only);
  EXPECT_EQ(std::set<std::string>(removed.begin(), removed.end()),
            (std::set<std::string>{"fastrtps_port7413", "fastrtps_port7413_el", "sem.fastrtps_port7413_mutex",
                                   "fastrtps_abcd", "fastrtps_abcd_el", "fastrtps_abcd_sl"}));
  for (const char* f : {"fastrtps_port7415", "fastrtps_port7415_el", "sem.fastrtps_port7415_mutex", "fastrtps_other",
                        "fastrtps_other_el"}) {
    EXPECT_TRUE(exists(f)) << f;
  }
}

}  // namespace

namespace {

// A process leaving the domain removes the domain's port families that no
// other live process uses (its own use does not count: it has deleted its
// participants), and nothing else: not a port another process holds, not
// one written in the last 2 s, not another domain's port, not a segment.
TEST_F(ShmSweepTest, RemoveDeadPortsTakesOnlyThisDomainsPortsNoOtherProcessUses) {
  for (const char* f : {"fastrtps_port7410", "sem.fastrtps_port7410_mutex", "fastrtps_port7411",
                        "sem.fastrtps_port7411_mutex", "fastrtps_port7412", "fastrtps_port7660",
                        "sem.fastrtps_port7660_mutex", "fastrtps_abcd", "fastrtps_abcd_el"}) {
    touch(f);
    fs::last_write_time(dir_ / f, fs::file_time_type::clock::now() - std::chrono::seconds(10));
  }
  touch("fastrtps_port7414");  // just written: a process joining the domain now, left alone
  hold_open("fastrtps_port7411");  // a live listener of domain 0 (forked first: it inherits no descriptor)
  const int own = ::open((dir_ / "fastrtps_port7412").c_str(), O_RDONLY);  // this process: does not count
  ASSERT_GE(own, 0);
  const auto removed = ShmSweep(0, dir_.string()).remove_dead_ports();
  ::close(own);
  EXPECT_EQ(std::set<std::string>(removed.begin(), removed.end()),
            (std::set<std::string>{"fastrtps_port7410", "sem.fastrtps_port7410_mutex", "fastrtps_port7412"}));
  for (const char* f : {"fastrtps_port7411", "sem.fastrtps_port7411_mutex", "fastrtps_port7660",
                        "sem.fastrtps_port7660_mutex", "fastrtps_abcd", "fastrtps_abcd_el", "fastrtps_port7414"}) {
    EXPECT_TRUE(exists(f)) << f;
  }
}

}  // namespace
