// Every configuration error names the key and the file, and nothing runs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hil/config/scenario.h"

namespace hil::config {
namespace {

namespace fs = std::filesystem;

class ScenarioFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text, const std::string& name = "s.yaml") {
    dir_ = fs::temp_directory_path() / ("hil_cfg_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  /// The error text of loading `text`, or "" if it loads.
  std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
    const std::string path = write(text);
    try {
      load_scenario(path, sets);
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "message must name the file: " << e.what();
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(ScenarioFile, ShippedScenariosLoad) {
  for (const char* name : {"paper_road1", "paper_road2_step", "bump", "iso8608_c"}) {
    const auto sc = load_scenario(std::string(HIL_SOURCE_DIR) + "/configs/scenarios/" + name + ".yaml");
    EXPECT_EQ(sc.name, name);
    EXPECT_EQ(sc.controller.mode, ControllerMode::fixed);
  }
}

TEST_F(ScenarioFile, DefaultsAreTable1AndTauOneThirtieth) {
  const auto sc = load_scenario(write("road: {type: paper1}\n"));
  EXPECT_EQ(sc.plant.vehicle.m_s_kg, 240.0);
  EXPECT_EQ(sc.plant.vehicle.k_t_npm, 124600.0);
  EXPECT_EQ(sc.plant.actuator.alpha_npm5, 4.51e13);
  EXPECT_DOUBLE_EQ(sc.plant.actuator.tau_s, 1.0 / 30.0);
  EXPECT_EQ(sc.sim.rate_hz, 1000.0);
  EXPECT_EQ(sc.plant.integrator.max_step_s, 1e-4);
  EXPECT_EQ(sc.controller.mode, ControllerMode::passive);
  EXPECT_FALSE(sc.plant.actuator_active);  // passive: f_a ≡ 0
}

TEST_F(ScenarioFile, UnknownKeyIsNamed) {
  const auto e = error_of("vehicle:\n  m_ss: 240\n");
  EXPECT_NE(e.find("vehicle.m_ss"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST_F(ScenarioFile, WrongTypeIsNamed) {
  const auto e = error_of("vehicle:\n  m_s: heavy\nactuator:\n  backlash: maybe\n");
  EXPECT_NE(e.find("vehicle.m_s = heavy: must be a number"), std::string::npos) << e;
  EXPECT_NE(e.find("actuator.backlash = maybe: must be true or false"), std::string::npos) << e;
}

TEST_F(ScenarioFile, OutOfRangeValuesAreNamedAllAtOnce) {
  const auto e = error_of("vehicle:\n  m_s: -240\nactuator:\n  tau: 0\nsim:\n  rate_hz: 0.5\n");
  EXPECT_NE(e.find("vehicle.m_s = -240"), std::string::npos) << e;
  EXPECT_NE(e.find("actuator.tau = 0"), std::string::npos) << e;
  EXPECT_NE(e.find("sim.rate_hz = 0.5"), std::string::npos) << e;
}

TEST_F(ScenarioFile, MissingFileAndSyntaxError) {
  EXPECT_THROW(load_scenario("/nonexistent/dir/x.yaml"), ConfigError);
  try {
    load_scenario("/nonexistent/dir/x.yaml");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.yaml: cannot open"), std::string::npos);
  }
  const auto e = error_of("vehicle: [unclosed\n");
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST_F(ScenarioFile, RoadErrorsAreNamed) {
  EXPECT_NE(error_of("road: {type: moon}\n").find("road.type"), std::string::npos);
  EXPECT_NE(error_of("road: {type: step, height_m: 5}\n").find("road.height_m"), std::string::npos);
  EXPECT_NE(error_of("road: {type: step, iso_class: C}\n").find("road.iso_class"), std::string::npos);
  const auto e = error_of("road: {type: table, file: missing.csv}\n");
  EXPECT_NE(e.find("missing.csv"), std::string::npos) << e;
}

TEST_F(ScenarioFile, OverridesApplyAndAreChecked) {
  const std::string path = write("road: {type: paper1}\ncontroller: {mode: fixed}\n");
  const auto sc = load_scenario(path, {"vehicle.m_s=300", "controller.gains.lambda1=25", "road.filter.enabled=true"});
  EXPECT_EQ(sc.plant.vehicle.m_s_kg, 300.0);
  EXPECT_EQ(sc.controller.gains.lambda1, 25.0);
  EXPECT_TRUE(sc.plant.road_filter.enabled);
  // The controller's model follows the plant, times the model-error factors.
  const auto sc2 = load_scenario(path, {"controller.model_error.m_s=1.2"});
  EXPECT_DOUBLE_EQ(sc2.controller.control.force.vehicle.m_s_kg, 288.0);
  EXPECT_EQ(sc2.plant.vehicle.m_s_kg, 240.0);
  try {
    load_scenario(path, {"vehicle.mass=3"});
    FAIL() << "unknown override accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.mass"), std::string::npos);
  }
  EXPECT_THROW(load_scenario(path, {"no_equals_sign"}), ConfigError);
}

TEST_F(ScenarioFile, NonHurwitzGainsAreRejected) {
  const auto e = error_of("controller:\n  mode: fixed\n  gains: {lambda2: -6, lambda5: 0}\n");
  EXPECT_NE(e.find("controller.gains.lambda2"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.gains.lambda5"), std::string::npos) << e;
}

TEST_F(ScenarioFile, ModeRequirements) {
  EXPECT_NE(error_of("controller: {mode: open_loop}\n").find("controller.open_loop.file"), std::string::npos);
  EXPECT_NE(error_of("controller: {mode: type2}\n").find("controller.tuner.weights"), std::string::npos);
  EXPECT_NE(error_of("controller: {mode: adaptive}\n").find("controller.mode"), std::string::npos);
  EXPECT_NE(error_of("sim: {plant_step: 0.002}\n").find("sim.plant_step"), std::string::npos);
}

TEST_F(ScenarioFile, RelativePathsResolveAgainstTheScenario) {
  const std::string path = write("road: {type: table, file: road.csv}\n");
  std::ofstream(dir_ / "road.csv") << "t,z_r\n0,0\n1,0.01\n";
  const auto sc = load_scenario(path);
  EXPECT_EQ(sc.road.table.file, (dir_ / "road.csv").lexically_normal().string());
}

}  // namespace
}  // namespace hil::config

namespace hil::config {
namespace {

// `faults:` (issue 17): each item read with its keys checked like any map;
// a bad item is an error naming faults[i].<key> and the file; nothing loads.
TEST(IngestChecks, ReadFromTheScenarioAndBadOnesNamed) {
  const std::string file = std::string(HIL_SOURCE_DIR) + "/configs/scenarios/paper_road1.yaml";
  const Scenario sc = load_scenario(file, {"ingest.checks.body_accel.stuck_samples=25",
                                           "ingest.checks.wheel_disp.max_rate=3", "ingest.checks.velocity_mismatch_mps=0.05",
                                           "ingest.checks.mismatch_samples=4", "ingest.checks.detect_gaps=false"});
  const auto& c = sc.ingest.checks;
  EXPECT_EQ(c.channels[static_cast<std::size_t>(SensorChannel::body_accel)].stuck_samples, 25U);
  EXPECT_EQ(c.channels[static_cast<std::size_t>(SensorChannel::wheel_disp)].max_rate, 3.0);
  EXPECT_EQ(c.velocity_mismatch_mps, 0.05);
  EXPECT_EQ(c.mismatch_samples, 4U);
  EXPECT_FALSE(c.detect_gaps);
  for (const std::string bad : {"ingest.checks.body_accel.stuck_samples=-3", "ingest.checks.body_accel.stuck_samples=1",
                                "ingest.checks.body_vel.max_rate=-1", "ingest.checks.body_vel.colour=red"}) {
    const std::string key = bad.substr(0, bad.find('='));
    try {
      (void)load_scenario(file, {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

class FaultsFile : public ::testing::Test {
 protected:
  std::string error_of(const std::string& faults) {
    dir_ = fs::temp_directory_path() / ("hil_cfg_faults_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    const auto p = (dir_ / "s.yaml").string();
    std::ofstream(p) << "road: {type: paper1}\nfaults:\n" << faults;
    try {
      scenario_ = load_scenario(p);
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
      return e.what();
    }
    return "";
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
  Scenario scenario_;
};

TEST_F(FaultsFile, AListOfSensorFaultsLoads) {
  ASSERT_EQ(error_of("  - {kind: stuck, channel: body_accel, start_s: 1.5, duration_s: 0.25}\n"
                     "  - {kind: spikes, channel: actuator_force, start_s: 0.5, value: 400, period_s: 0.1}\n"),
            "");
  ASSERT_EQ(scenario_.sensor_faults.size(), 2U);
  EXPECT_EQ(scenario_.sensor_faults[0].kind, model::SensorFaultKind::stuck);
  EXPECT_EQ(scenario_.sensor_faults[0].channel, SensorChannel::body_accel);
  EXPECT_EQ(scenario_.sensor_faults[0].start_s, 1.5);
  EXPECT_EQ(scenario_.sensor_faults[0].duration_s, 0.25);
  EXPECT_EQ(scenario_.sensor_faults[1].channel, SensorChannel::actuator_force);
  EXPECT_TRUE(std::isinf(scenario_.sensor_faults[1].duration_s)) << "absent: to the end of the run";
  EXPECT_EQ(scenario_.sensor_faults[1].period_s, 0.1);
}

TEST_F(FaultsFile, BadItemsNameTheirKey) {
  EXPECT_NE(error_of("  - {kind: jammed, channel: body_accel}\n").find("faults[0].kind"), std::string::npos);
  EXPECT_NE(error_of("  - {kind: offset, channel: tyre}\n").find("faults[0].channel"), std::string::npos);
  EXPECT_NE(error_of("  - {kind: offset, channel: body_accel, colour: red}\n").find("faults[0].colour"),
            std::string::npos);
  EXPECT_NE(error_of("  - {channel: body_accel}\n").find("faults[0].kind"), std::string::npos);
  EXPECT_NE(error_of("  - {kind: offset, channel: body_accel, duration_s: -1}\n").find("faults[0].duration_s"),
            std::string::npos);
  const std::string overlap = error_of("  - {kind: offset, channel: body_vel, value: 0.1}\n"
                                       "  - {kind: stuck, channel: body_vel, start_s: 2}\n");
  EXPECT_NE(overlap.find("faults[1].kind"), std::string::npos) << overlap;
  EXPECT_NE(overlap.find("overlaps faults[0]"), std::string::npos) << overlap;
  EXPECT_NE(error_of("  - 3\n").find("faults[0]"), std::string::npos);
  const std::string not_a_list = error_of(" {kind: offset}\n");
  EXPECT_NE(not_a_list.find("must be a list"), std::string::npos) << not_a_list;
  // What a kind needs is required, what it does not use is refused.
  EXPECT_NE(error_of("  - {kind: gain, channel: body_accel}\n").find("faults[0].value"), std::string::npos);
  EXPECT_NE(error_of("  - {kind: spikes, channel: body_accel, value: 1}\n").find("faults[0].period_s"),
            std::string::npos);
  EXPECT_NE(error_of("  - {kind: stuck, channel: body_accel, value: 1}\n").find("faults[0].value"),
            std::string::npos);
  EXPECT_NE(error_of("  - {kind: offset, channel: body_accel, value: 1, period_s: 1}\n").find("faults[0].period_s"),
            std::string::npos);
  EXPECT_NE(error_of("  - {kind: offset, channel: body_accel, value: 1, start_s: 99}\n").find("faults[0].start_s"),
            std::string::npos)
      << "a fault after the run's end";
}

TEST_F(FaultsFile, SensorAndActuatorFaultsMixInOneListAndKeepTheirItemKeys) {
  ASSERT_EQ(error_of("  - {kind: valve_gain, start_s: 0.5, duration_s: 1, value: 0.4}\n"
                     "  - {kind: offset, channel: body_accel, value: 0.2}\n"
                     "  - {kind: spool_stuck, start_s: 2}\n"
                     "  - {kind: supply_pressure, start_s: 1, value: 5e6}\n"),
            "");
  ASSERT_EQ(scenario_.actuator_faults.size(), 3U);
  ASSERT_EQ(scenario_.sensor_faults.size(), 1U);
  EXPECT_EQ(scenario_.actuator_faults[0].kind, model::ActuatorFaultKind::valve_gain);
  EXPECT_EQ(scenario_.actuator_faults[0].value, 0.4);
  EXPECT_EQ(scenario_.actuator_faults[1].kind, model::ActuatorFaultKind::spool_stuck);
  EXPECT_TRUE(std::isinf(scenario_.actuator_faults[1].duration_s));
  EXPECT_EQ(scenario_.actuator_faults[2].value, 5e6);
  EXPECT_EQ(scenario_.actuator_fault_items, (std::vector<std::uint32_t>{0, 2, 3}));
  EXPECT_EQ(scenario_.sensor_fault_items, (std::vector<std::uint32_t>{1}));
  // Errors name the item's place in the file, not its place among its kind.
  const std::string overlap = error_of("  - {kind: offset, channel: body_accel, value: 0.2}\n"
                                       "  - {kind: leakage, value: 5}\n"
                                       "  - {kind: stuck, channel: body_vel}\n"
                                       "  - {kind: leakage, start_s: 1, value: 9}\n");
  EXPECT_NE(overlap.find("faults[3].kind"), std::string::npos) << overlap;
  EXPECT_NE(overlap.find("overlaps faults[1]"), std::string::npos) << overlap;
  EXPECT_NE(error_of("  - {kind: stuck, channel: body_vel}\n  - {kind: valve_gain, value: 2}\n").find("faults[1].value"),
            std::string::npos);
  EXPECT_NE(error_of("  - {kind: offset, channel: body_vel, value: 1}\n  - {kind: offset, channel: body_vel, value: 1, "
                     "start_s: 50}\n  - {kind: leakage, value: 1, start_s: 50}\n")
                .find("faults[2].start_s"),
            std::string::npos)
      << "an actuator fault after the run's end";
}

TEST_F(FaultsFile, ActuatorFaultsRefuseWhatTheyDoNotUse) {
  EXPECT_NE(error_of("  - {kind: valve_gain, channel: body_accel, value: 0.5}\n").find("faults[0].channel"),
            std::string::npos);
  EXPECT_NE(error_of("  - {kind: valve_gain}\n").find("faults[0].value"), std::string::npos) << "value required";
  EXPECT_NE(error_of("  - {kind: spool_stuck, value: 0.001}\n").find("faults[0].value"), std::string::npos);
  EXPECT_NE(error_of("  - {kind: leakage, value: 3, period_s: 1}\n").find("faults[0].period_s"), std::string::npos);
  EXPECT_NE(error_of("  - {kind: supply_pressure, value: 2e7}\n").find("faults[0].value"), std::string::npos)
      << "above the nominal supply";
  const std::string no_bypass = error_of("  - {kind: bypass_stuck, value: 1}\nactuator: {bypass: {enabled: false}}\n");
  EXPECT_NE(no_bypass.find("faults[0].kind"), std::string::npos) << no_bypass;
  EXPECT_NE(no_bypass.find("needs a bypass"), std::string::npos) << no_bypass;
}

TEST_F(FaultsFile, AnEmptyListAndANullOneAreNoFaults) {
  EXPECT_EQ(error_of(" []\n"), "");
  EXPECT_TRUE(scenario_.sensor_faults.empty());
  EXPECT_EQ(error_of(""), "") << "faults: with every item commented out";
  EXPECT_TRUE(scenario_.sensor_faults.empty());
}

TEST_F(FaultsFile, ListItemsCannotBeOverriddenOneByOne) {
  ASSERT_EQ(error_of("  - {kind: offset, channel: body_accel, value: 1}\n"), "");
  const std::string path = (dir_ / "s.yaml").string();
  try {
    (void)load_scenario(path, {"faults[0].value=2"});
    ADD_FAILURE() << "a --set into a list item was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("set the whole list"), std::string::npos) << e.what();
  }
  const Scenario sc = load_scenario(path, {"faults=[{kind: offset, channel: body_accel, value: 2}]"});
  ASSERT_EQ(sc.sensor_faults.size(), 1U);
  EXPECT_EQ(sc.sensor_faults[0].value, 2.0);
}

}  // namespace
}  // namespace hil::config
