#pragma once
// The base fixture of the multi-process tests: children are killed (process
// group) whatever happens, and at the end nothing new may be left in
// /dev/shm except the leftovers of a process the test killed on purpose,
// which the fixture removes first (as hil launch must after a crash).

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "hil/rig/topic_types.h"
#include "rig_test_util.h"

namespace hil::rig::test {

class RigProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test_dir(std::string(info->test_suite_name()) + "_" + info->name());
    children_ = std::make_unique<Children>(dir_);
  }

  void TearDown() override {
    if (HasFailure() && children_) {
      std::cerr << "logs in " << dir_ << ":\n" << children_->all_logs();
    }
    std::set<std::string> used = children_->used_files();
    std::set<long> pids16{static_cast<long>(::getpid() & 0xffff)};
    for (pid_t p : children_->pids()) pids16.insert(static_cast<long>(p & 0xffff));
    children_.reset();  // SIGKILLs every process group still alive
    // Ours: a file one of our processes used, a port of our domain, a
    // data-sharing pool of one of our pids. Other engineers' tests run
    // meanwhile: their files are not this test's to judge.
    auto ours = [&](const std::string& f) {
      return used.count(f) > 0 || killed_files_.count(f) > 0 || of_domain(f) || pids16.count(datasharing_pid16(f)) > 0;
    };
    std::set<std::string> to_remove;
    for (const auto& f : shm_.leaked()) {
      if (ours(f) && !killed_files_.empty() && (killed_files_.count(f) > 0 || of_domain(f))) to_remove.insert(f);
    }
    const std::size_t removed = ShmWatch::remove(to_remove);
    if (!killed_files_.empty()) {
      std::cout << "[measured] /dev/shm leftovers of the SIGKILLed process removed: " << removed << "\n";
    }
    std::string list;
    for (const auto& f : shm_.leaked()) {
      if (ours(f)) list += f + " ";
    }
    EXPECT_TRUE(list.empty()) << "left in /dev/shm: " << list;
  }

  /// "domain_id=<d>", and remembers d (the test's ports in /dev/shm).
  std::string domain(int d) {
    domain_ = d;
    return "domain_id=" + std::to_string(d);
  }
  /// Overrides that keep a rig on this host: UDP on 127.0.0.1 only, unicast
  /// discovery to 127.0.0.1 (plus shared memory with transport=default).
  static std::vector<std::string> loopback(const std::string& transport = "default") {
    return {"transport.transport=" + transport, "transport.interfaces=[127.0.0.1]",
            "transport.initial_peers=[127.0.0.1]"};
  }
  static std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }

  /// A shared-memory port file (or its mutex) of this test's DDS domain: Fast
  /// DDS derives ports from the domain id (7400 + 250 * domain + ...). After
  /// a SIGKILL the port mutexes (sem.fastrtps_port<P>_mutex) the killed
  /// process opened stay behind although it did not hold them mapped.
  bool of_domain(const std::string& f) const {
    if (domain_ < 0) return false;
    const auto p = f.find("fastrtps_port");
    if (p == std::string::npos) return false;
    const long port = std::strtol(f.c_str() + p + 13, nullptr, 10);
    return port >= 7400 + 250 * domain_ && port < 7400 + 250 * (domain_ + 1);
  }

  /// SIGKILLs child `name`, remembering its /dev/shm files first.
  void kill_hard(const std::string& name) {
    for (auto& f : shm_files_of(children_->pid(name))) killed_files_.insert(f);
    children_->signal(name, SIGKILL);
    ASSERT_TRUE(children_->wait(name, std::chrono::milliseconds(5000)));
  }

  void start_services(const std::string& rig, const std::vector<std::string>& sets,
                      const std::map<std::string, std::vector<std::string>>& extra = {}) {
    for (const auto& [name, exe] : services()) {
      const auto it = extra.find(name);
      children_->start(name, bin(exe), service_args(rig, sets, it == extra.end() ? std::vector<std::string>{} : it->second));
    }
  }

  /// Waits for every child; on a timeout the test fails (and TearDown kills them).
  void expect_all_exit_cleanly(std::chrono::milliseconds timeout, const std::set<std::string>& except = {}) {
    ASSERT_TRUE(children_->wait_all(timeout)) << "processes still running after " << timeout.count() << " ms";
    for (const auto& n : children_->names()) {
      if (except.count(n)) continue;
      EXPECT_EQ(children_->exit_code(n), 0) << n << " exit code";
    }
  }

  ShmWatch shm_;  // first: the snapshot predates every process of the test
  std::string dir_;
  std::unique_ptr<Children> children_;
  std::set<std::string> killed_files_;
  int domain_ = -1;  ///< the test's DDS domain (set it before kill_hard)
};

}  // namespace hil::rig::test
