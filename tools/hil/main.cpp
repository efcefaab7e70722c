// `hil <command> [args...]`: the user's single entry point. Each command is its
// own executable `hil-<command>` beside this one (git style), so every tool is
// built, tested and owned on its own and a rig bench can install only some.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace {

struct Command {
  const char* name;
  const char* summary;
};

constexpr Command kCommands[] = {
    {"sim", "run a scenario in one process (golden reference, sweeps)"},
    {"launch", "start, supervise and stop every process of a DDS rig"},
    {"record", "record rig topics into a session file (SQLite)"},
    {"replay", "publish a recorded session; --compare against a live controller"},
    {"bag", "inspect and export session files (info, export csv|mcap)"},
    {"monitor", "live rates, latency and deadline misses of a running rig"},
    {"bench", "benchmarks against baselines measured in the same run"},
    {"plot", "PNG figures from run CSVs"},
    {"table", "metrics JSON files side by side, with ratios to a reference run"},
    {"fuzz", "mutation campaigns over the scenario, rig and session parsers (no crash, only named errors)"},
    {"report", "regenerate docs/results.md from the scenario matrix"},
    {"train", "collect data and train the fuzzy gain tuner"},
};

std::filesystem::path self_dir(const char* argv0) {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) p = std::filesystem::absolute(argv0);
  return p.parent_path();
}

void usage(const std::filesystem::path& dir) {
  std::printf("usage: hil <command> [--help] [args...]\n\ncommands:\n");
  for (const auto& c : kCommands) {
    const bool present = std::filesystem::exists(dir / (std::string("hil-") + c.name));
    std::printf("  %-8s %s%s\n", c.name, c.summary, present ? "" : "  (not built)");
  }
  std::printf("\n`hil <command> --help` shows a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  const auto dir = self_dir(argv[0]);
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    usage(dir);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  const auto exe = dir / ("hil-" + name);
  if (!std::filesystem::exists(exe)) {
    std::fprintf(stderr, "hil: unknown command '%s' (no %s)\n\n", name.c_str(), exe.c_str());
    usage(dir);
    return 2;
  }
  std::vector<char*> args;
  std::string exe_str = exe.string();
  args.push_back(exe_str.data());
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  ::execv(exe_str.c_str(), args.data());
  std::fprintf(stderr, "hil: cannot run %s: %s\n", exe_str.c_str(), std::strerror(errno));
  return 127;
}
