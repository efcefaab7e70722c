// The hardware swap: the rig with the plant replaced by hil-bridge +
// hil-daq-standin (deploy/rigs/bridge_daq.yaml, the DAQ's UDP protocol in
// between) gives the same run as the plain rig, bit for bit in lockstep:
// without sensor noise, and with it (the noise is drawn from the scenario's
// seeded generator in the same order on either side).
#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

#include "launch_util.h"

namespace hil::launch::test {
namespace {

/// Runs `rig` for 1 s of the scenario with `sets` (a later scenario.duration wins); returns the CSV text.
std::string run_rig(const std::string& rig, int domain, const std::vector<std::string>& sets, const fs::path& dir,
                    const std::string& tag, std::string& log) {
  std::vector<std::string> a = {bin("hil-launch"), rig, "--set", "domain_id=" + std::to_string(domain), "--set",
                                "scenario.duration=1", "--out", (dir / (tag + ".csv")).string(), "--metrics",
                                (dir / (tag + ".json")).string()};
  for (const auto& s : sets) a.insert(a.end(), {"--set", s});
  const auto r = run(a, dir / (tag + ".log"));
  log = r.output;
  EXPECT_EQ(r.code, 0) << tag << ":\n" << r.output;
  return read_file(dir / (tag + ".csv"));
}

/// The DAQ link's UDP ports for one test.
std::vector<std::string> ports(int base) {
  const std::string daq = "127.0.0.1:" + std::to_string(base);
  const std::string host = "127.0.0.1:" + std::to_string(base + 1);
  return {"processes.daq.args=[--listen, '" + daq + "', --host, '" + host + "']",
          "processes.bridge.args=[--listen, '" + host + "', --daq, '" + daq + "']"};
}

void expect_same_run(const std::vector<std::string>& scenario_sets, int bridge_domain, int plain_domain, int port,
                     const std::string& name, int rows = 1000, bool bypass_opens = false) {
  ShmWatch shm({bridge_domain, plain_domain});
  const auto dir = temp_dir(name);
  std::vector<std::string> bridge_sets = ports(port);
  bridge_sets.insert(bridge_sets.end(), scenario_sets.begin(), scenario_sets.end());
  std::string blog, plog;
  const std::string bridge = run_rig(src("deploy/rigs/bridge_daq.yaml"), bridge_domain, bridge_sets, dir, "bridge", blog);
  const std::string plain = run_rig(src("configs/rigs/default.yaml"), plain_domain, scenario_sets, dir, "plain", plog);
  EXPECT_NE(blog.find("[daq]"), std::string::npos) << blog;
  EXPECT_NE(blog.find("[bridge]"), std::string::npos) << blog;
  const std::string n = std::to_string(rows);
  EXPECT_NE(blog.find("rows: " + n + " of " + n + " collected"), std::string::npos) << blog;
  ASSERT_GT(plain.size(), 1000U);
  // The run opens the bypass (its column is not all zeros) exactly when asked to.
  std::istringstream lines(plain);
  std::string line, cell;
  std::getline(lines, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, cell, ',');) header.push_back(cell);
  const auto col = static_cast<std::size_t>(std::find(header.begin(), header.end(), "bypass") - header.begin());
  ASSERT_LT(col, header.size()) << "no bypass column";
  bool opened = false;
  while (std::getline(lines, line)) {
    std::istringstream row(line);
    for (std::size_t c = 0; c <= col && std::getline(row, cell, ','); ++c) {
    }
    opened = opened || std::stod(cell) > 0.0;
  }
  EXPECT_EQ(opened, bypass_opens) << "the bypass column of the plain run";
  EXPECT_TRUE(bridge == plain) << "the bridge + DAQ run differs from the plain rig's";
  std::ifstream bj(dir / "bridge.json");
  std::ifstream pj(dir / "plain.json");
  const auto b = nlohmann::json::parse(bj);
  const auto p = nlohmann::json::parse(pj);
  EXPECT_EQ(b["metrics"], p["metrics"]);
  EXPECT_EQ(b["safe_state_entries"], 0);
  EXPECT_EQ(join(shm.orphans()), "");
  fs::remove_all(dir);
}

TEST(Bridge, LockstepEqualsPlainRig) { expect_same_run({}, 205, 206, 6610, "bridge_plain"); }

TEST(Bridge, WithSensorNoiseEqualsPlainRig) {
  expect_same_run({"scenario.sensors.seed=7", "scenario.sensors.body_accel.noise_std=0.05",
                   "scenario.sensors.body_disp.noise_std=1e-4", "scenario.sensors.actuator_force.noise_std=5"},
                  207, 208, 6620, "bridge_noise");
}

/// The saturation-aware blend's bypass command crosses the link (DAQ
/// protocol v2) and the unit's bypass opening comes back in PLANT_TRUTH: the
/// printed 10 cm step opens the bypass, and the bridge run is still the plain
/// rig's bit for bit.
TEST(Bridge, BypassCrossesTheLink) {
  expect_same_run({"scenario=" + src("configs/scenarios/paper_road2_step.yaml"), "scenario.duration=1.5"}, 216, 217,
                  6630, "bridge_bypass", 1500, true);
}

}  // namespace
}  // namespace hil::launch::test
