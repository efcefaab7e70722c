// The fuzz campaigns (tools/fuzz): the mutator is deterministic and edits;
// the campaign tells accepted inputs, named errors and defects apart (a
// target that throws an undocumented exception or an unnamed error is
// counted as a defect, a stuck one ends the process); and the project's
// three parsers survive a short campaign each with no defect.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "hil/core/problems.h"
#include "hil/fuzz/campaign.h"
#include "hil/fuzz/mutator.h"

namespace hil::fuzz {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("hil_test_fuzz_" + name + "_" + std::to_string(::getpid()));
}

TEST(Mutator, DeterministicForASeedAndEditing) {
  const std::string in = "sim:\n  rate_hz: 1000\nroad:\n  type: bump\n";
  Mutator a(7, Mutator::yaml_dictionary()), b(7, Mutator::yaml_dictionary()), c(8, Mutator::yaml_dictionary());
  int changed = 0, same_as_other_seed = 0;
  for (int i = 0; i < 200; ++i) {
    const std::string x = a.mutate(in, in), y = b.mutate(in, in), z = c.mutate(in, in);
    EXPECT_EQ(x, y) << i;
    changed += x != in;
    same_as_other_seed += x == z;
  }
  EXPECT_GT(changed, 180);
  EXPECT_LT(same_as_other_seed, 20);
}

TEST(Mutator, KeysOfYaml) {
  const auto keys = Mutator::keys_of({"a: 1\n  b_2: x\n- c: [1]\nnot a key\nd:e\n"});
  EXPECT_EQ(keys, (std::vector<std::string>{"a: ", "b_2: ", "c: "}));
}

Target fake(std::function<Outcome(const std::string&)> run) {
  Target t;
  t.name = "fake";
  t.corpus = {"abc", "defgh"};
  t.dictionary = {"x"};
  t.run = std::move(run);
  return t;
}

TEST(Campaign, ClassifiesEveryOutcome) {
  int calls = 0;
  const auto t = fake([&](const std::string&) {
    ++calls;
    if (calls % 3 == 0) return Outcome{Outcome::Kind::defect, "boom"};
    if (calls % 3 == 1) return Outcome{Outcome::Kind::named_error, "input.yaml: bad"};
    return Outcome{};
  });
  CampaignOptions o;
  o.inputs = 300;
  const auto r = run_campaign(t, o);
  EXPECT_EQ(r.inputs, 300U);
  EXPECT_EQ(r.defects, 100U);
  EXPECT_EQ(r.named_errors, 100U);
  EXPECT_EQ(r.accepted, 100U);
  EXPECT_EQ(r.defect_examples.size(), 5U);
}

TEST(CampaignDeathTest, AStuckInputEndsTheProcessAndIsSaved) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // Not per pid: the death test's child (threadsafe style) is another process.
  const fs::path saved = fs::temp_directory_path() / "hil_test_fuzz_hang_input";
  fs::remove(saved);
  const auto t = fake([](const std::string& in) {
    if (in.find('x') != std::string::npos) std::this_thread::sleep_for(std::chrono::seconds(30));
    return Outcome{};
  });
  CampaignOptions o;
  o.inputs = 1000;
  o.hang_limit_s = 0.3;
  o.hang_file = saved;
  EXPECT_EXIT(run_campaign(t, o), testing::ExitedWithCode(kHangExitCode), "a hang");
  ASSERT_TRUE(fs::exists(saved));
  fs::remove(saved);
}

/// The real parsers: a short campaign each, from the project's own files.
/// Both outcomes are reached (the corpus is accepted, the mutations mostly
/// rejected) and no input gives a defect.
void expect_no_defect(const std::string& name, std::uint64_t inputs) {
  Workspace ws(scratch(name), HIL_SOURCE_DIR);
  const auto t = make_target(name, ws);
  CampaignOptions o;
  o.inputs = inputs;
  o.seed = 20261222;
  const auto r = run_campaign(t, o);
  EXPECT_EQ(r.defects, 0U) << (r.defect_examples.empty() ? "" : r.defect_examples.front());
  for (const auto& d : r.defect_examples) ADD_FAILURE() << d;
  EXPECT_GE(r.accepted, inputs / 16) << "every 16th input is an unmutated corpus file, which loads";
  EXPECT_GT(r.named_errors, inputs / 4);
}

TEST(FuzzParsers, ScenarioLoader) { expect_no_defect("scenario", 3000); }
TEST(FuzzParsers, RigLoader) { expect_no_defect("rig", 2000); }
TEST(FuzzParsers, SessionReader) { expect_no_defect("session", 2000); }

}  // namespace
}  // namespace hil::fuzz
