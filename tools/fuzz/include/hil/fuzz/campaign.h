#pragma once
/// @file campaign.h
/// Fuzz campaigns over the project's input parsers (issue 20): the scenario
/// loader, the rig loader and the session reader, each fed mutated copies of
/// real inputs (the project's own configs, a session written here). The
/// property checked for every input: the parser accepts it or throws the
/// error type it documents with a message that names the input file; any
/// other exception is a defect, a crash ends the process (with the
/// sanitizers: their report), and an input that takes longer than the hang
/// limit ends it too, after saving the input.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace hil::fuzz {

/// What one input did.
struct Outcome {
  enum class Kind { accepted, named_error, defect } kind = Kind::accepted;
  std::string text;  ///< the error message (named_error, defect)
};

/// One parser under test.
struct Target {
  std::string name;
  std::vector<std::string> corpus;      ///< valid inputs the mutations start from
  std::vector<std::string> dictionary;  ///< tokens the mutator inserts
  std::function<Outcome(const std::string& input)> run;
};

/// A scratch directory laid out like configs/ (gains, tuners and scenarios
/// linked to the source tree) so that the inputs' relative references
/// resolve as they do for the real files.
class Workspace {
 public:
  Workspace(const std::filesystem::path& root, const std::filesystem::path& source_dir);
  ~Workspace();
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  const std::filesystem::path& root() const noexcept { return root_; }
  const std::filesystem::path& source_dir() const noexcept { return source_dir_; }

 private:
  std::filesystem::path root_;
  std::filesystem::path source_dir_;
};

Target scenario_target(const Workspace& w);
Target rig_target(const Workspace& w);
Target session_target(const Workspace& w);
/// "scenario", "rig" or "session". @throws std::invalid_argument
Target make_target(const std::string& name, const Workspace& w);

struct CampaignResult {
  std::uint64_t inputs = 0;
  std::uint64_t accepted = 0;
  std::uint64_t named_errors = 0;
  std::uint64_t defects = 0;
  std::vector<std::string> defect_examples;   ///< the first few, each with the input's index
  std::map<std::string, std::uint64_t> error_kinds;  ///< named errors by their first words
  double wall_s = 0.0;
  double slowest_input_s = 0.0;
};

struct CampaignOptions {
  std::uint64_t inputs = 10000;
  std::uint64_t seed = 1;
  double hang_limit_s = 10.0;  ///< one input longer than this: saved, then the process ends (exit 86)
  std::filesystem::path hang_file;  ///< where that input goes
  std::filesystem::path defect_dir;  ///< if set: the first defects' inputs are saved here (defect_<index>)
  std::function<void(const CampaignResult&)> progress;  ///< every ~10 % (may be empty)
  std::function<bool()> stop;  ///< polled before each input: true ends the campaign early (may be empty)
};

inline constexpr int kHangExitCode = 86;

CampaignResult run_campaign(const Target& target, const CampaignOptions& options);

}  // namespace hil::fuzz
