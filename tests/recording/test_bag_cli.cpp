// hil bag on good, missing, corrupt and truncated files, and unknown topics:
// clear errors on stderr and exit code 2.

#include <gtest/gtest.h>

#include "hil/recording/cdr.h"
#include "hil/recording/session.h"
#include "hil/recording/types.h"
#include "samples.h"
#include "test_support.h"

namespace hil::recording::test {
namespace {

fs::path good_session(const fs::path& dir) {
  const fs::path p = dir / "good.db3";
  SessionWriter w(p.string(), {});
  const auto t = w.add_topic("hil/plant_state", "hil_idl::PlantState",
                             std::string(find_type("PlantState")->resolved_idl()), qos_to_json({}));
  w.begin();
  for (std::uint64_t k = 0; k < 2000; ++k) {
    w.add_message(t, 1, 1, 1'000'000 * static_cast<std::int64_t>(k + 1), k + 1, k, encode_cdr(plant_state(k)));
  }
  w.commit();
  w.finalize();
  return p;
}

TEST(BagCli, ClearErrors) {
  const auto dir = temp_dir("bagcli");
  const auto good = good_session(dir);
  auto r = run({bin("hil-bag"), "info", good.string()}, dir / "ok.log");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("hil/plant_state"), std::string::npos);
  EXPECT_NE(r.output.find("2000"), std::string::npos);
  r = run({bin("hil-bag"), "export", good.string(), "--csv", (dir / "csv").string(), "--mcap",
           (dir / "x.mcap").string()},
          dir / "export.log");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("no run.csv"), std::string::npos) << r.output;  // said, not hidden
  const std::string csv = read_file(dir / "csv" / "hil_plant_state.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "source_ns,reception_ns,sequence,stamp.frame_seq,stamp.frame_stamp_ns,t_s,z_s_m,dz_s_mps,ddz_s_mps2,"
            "z_u_m,dz_u_mps,ddz_u_mps2,f_a_n,x_sp_m,valid,reject_mask");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2001);

  auto expect_error = [&](const std::vector<std::string>& args, const std::string& text, const char* log) {
    const auto e = run(args, dir / log);
    EXPECT_EQ(e.code, 2) << e.output;
    EXPECT_NE(e.output.find(text), std::string::npos) << e.output;
  };
  expect_error({bin("hil-bag"), "info", (dir / "missing.db3").string()}, "no such file", "missing.log");
  write_file(dir / "garbage.db3", std::string(5000, 'x'));
  expect_error({bin("hil-bag"), "info", (dir / "garbage.db3").string()}, "not a session file", "garbage.log");
  const std::string bytes = read_file(good);
  write_file(dir / "trunc.db3", bytes.substr(0, bytes.size() / 3));
  expect_error({bin("hil-bag"), "info", (dir / "trunc.db3").string()}, "truncated", "trunc.log");
  expect_error({bin("hil-bag"), "export", (dir / "trunc.db3").string(), "--csv", (dir / "t").string()}, "truncated",
               "trunc2.log");
  {
    std::string corrupt = bytes;
    for (std::size_t i = 8192; i < corrupt.size(); i += 5) corrupt[i] = static_cast<char>(0x5A);
    write_file(dir / "corrupt.db3", corrupt);
    expect_error({bin("hil-bag"), "info", (dir / "corrupt.db3").string()}, "corrupt", "corrupt.log");
  }
  expect_error({bin("hil-bag"), "export", good.string(), "--csv", (dir / "u").string(), "--topics", "nope"},
               "no topic 'nope'", "unknown.log");
  expect_error({bin("hil-bag"), "export", good.string(), "--mcap", (dir / "u.mcap").string(), "--topics",
                "hil/force_demand"},
               "no topic 'hil/force_demand'", "unknown2.log");
  expect_error({bin("hil-bag"), "export", good.string()}, "--csv", "nothing.log");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hil::recording::test
