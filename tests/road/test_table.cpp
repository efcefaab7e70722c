// Measured road table: interpolation, end holding, header/comment handling,
// and every error case with file and line in the message (temporary files).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "hil/road/table.h"

namespace hil::road {
namespace {

namespace fs = std::filesystem;

/// A temporary CSV file removed at scope exit.
class TempCsv {
 public:
  TempCsv(const std::string& name, const std::string& text) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            (std::string("hil_road_") + info->name() + "_" + name + ".csv");
    std::ofstream out(path_, std::ios::binary);
    out << text;
  }
  ~TempCsv() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  TempCsv(const TempCsv&) = delete;
  TempCsv& operator=(const TempCsv&) = delete;
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

/// The message load_road_table throws for this text ("" if it does not throw).
std::string error_for(const std::string& text) {
  const TempCsv f("bad", text);
  try {
    (void)load_road_table(f.path());
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f.path()), std::string::npos) << "message does not name the file: " << m;
    EXPECT_NE(m.find("road.file"), std::string::npos) << m;
    return m;
  }
  return "";
}

TEST(TableRoad, InterpolatesLinearlyWithSegmentSlope) {
  const TempCsv f("ok", "t,z_r\n0,0\n1,0.1\n3,-0.1\n");
  const auto r = load_road_table(f.path());
  ASSERT_EQ(r->rows(), 3u);
  EXPECT_DOUBLE_EQ(r->sample(0.5).z_r_m, 0.05);
  EXPECT_DOUBLE_EQ(r->sample(0.5).dz_r_mps, 0.1);
  EXPECT_DOUBLE_EQ(r->sample(2.0).z_r_m, 0.0);
  EXPECT_DOUBLE_EQ(r->sample(2.0).dz_r_mps, -0.1);
  // At a node: its value, and the slope of the segment starting there.
  EXPECT_DOUBLE_EQ(r->sample(1.0).z_r_m, 0.1);
  EXPECT_DOUBLE_EQ(r->sample(1.0).dz_r_mps, -0.1);
  EXPECT_DOUBLE_EQ(r->sample(0.0).dz_r_mps, 0.1);
  // Outside the range: end values held, no slope.
  EXPECT_EQ(r->sample(-1.0).z_r_m, 0.0);
  EXPECT_EQ(r->sample(-1.0).dz_r_mps, 0.0);
  EXPECT_EQ(r->sample(3.0).z_r_m, -0.1);
  EXPECT_EQ(r->sample(3.0).dz_r_mps, 0.0);
  EXPECT_EQ(r->sample(100.0).z_r_m, -0.1);
  EXPECT_EQ(r->sample(100.0).dz_r_mps, 0.0);
  EXPECT_NE(r->describe().find("3 rows"), std::string::npos);
}

TEST(TableRoad, HeaderIsOptionalCommentsBlanksAndCrlfAreAccepted) {
  const TempCsv a("noheader", "0,1\n2,3");  // no trailing newline either
  EXPECT_DOUBLE_EQ(load_road_table(a.path())->sample(1.0).z_r_m, 2.0);
  const TempCsv b("crlf", "# measured on track 3\r\n\r\ntime , height\r\n 0 , 1 \r\n\t2,\t3\r\n");
  const auto r = load_road_table(b.path());
  EXPECT_EQ(r->rows(), 2u);
  EXPECT_DOUBLE_EQ(r->sample(1.0).z_r_m, 2.0);
  const TempCsv c("sci", "t,z_r\n0,1e-3\n1e-1,+2.5E-3\n");
  EXPECT_DOUBLE_EQ(load_road_table(c.path())->sample(0.05).z_r_m, 1.75e-3);
}

TEST(TableRoad, MatchesADenseAnalyticProfile) {
  // z = 0.01 t² tabulated at 0.1 s: linear interpolation error <= h² max|z''| / 8.
  std::string text = "t,z_r\n";
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.1 * i;
    text += std::to_string(t) + "," + std::to_string(0.01 * t * t) + "\n";
  }
  const TempCsv f("dense", text);
  const auto r = load_road_table(f.path());
  for (double t = 0.0; t < 5.0; t += 0.0137) {
    EXPECT_NEAR(r->sample(t).z_r_m, 0.01 * t * t, 0.1 * 0.1 * 0.02 / 8.0 + 2e-6) << t;
    EXPECT_NEAR(r->sample(t).dz_r_mps, 0.02 * t, 0.02 * 0.1 / 2.0 + 5e-5) << t;
  }
}

TEST(TableRoad, EveryErrorNamesFileAndLine) {
  std::string m = error_for("t,z_r\n0,0\n");
  EXPECT_NE(m.find("at least 2 data rows"), std::string::npos) << m;
  EXPECT_NE(m.find("found 1"), std::string::npos) << m;

  m = error_for("t,z_r\n");
  EXPECT_NE(m.find("found 0"), std::string::npos) << m;
  m = error_for("");
  EXPECT_NE(m.find("found 0"), std::string::npos) << m;

  m = error_for("t,z_r\n0,0\n1,0\n1,0.1\n");
  EXPECT_NE(m.find(":4:"), std::string::npos) << m;
  EXPECT_NE(m.find("strictly increasing"), std::string::npos) << m;

  m = error_for("0,0\n2,0\n1,0.1\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;

  m = error_for("t,z_r\n0,0\n1,abc\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;
  EXPECT_NE(m.find("'abc' is not a number"), std::string::npos) << m;

  m = error_for("t,z_r\n0,0\n# comment\n\nx,1\n");
  EXPECT_NE(m.find(":5:"), std::string::npos) << m;  // comments and blanks are counted

  m = error_for("t,z_r\n0,0\n1,nan\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;
  EXPECT_NE(m.find("not finite"), std::string::npos) << m;

  m = error_for("t,z_r\n0,0\ninf,1\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;
  EXPECT_NE(m.find("not finite"), std::string::npos) << m;

  m = error_for("t,z_r\n0,0,0\n1,1\n");
  EXPECT_NE(m.find(":2:"), std::string::npos) << m;
  EXPECT_NE(m.find("found 3"), std::string::npos) << m;

  m = error_for("t,z_r\n0\n1,1\n");
  EXPECT_NE(m.find(":2:"), std::string::npos) << m;
  EXPECT_NE(m.find("found 1"), std::string::npos) << m;

  m = error_for("t,z_r\n0,0\n1,\n");
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;

  m = error_for("t;z_r\n0;0\n1;1\n");  // wrong separator
  EXPECT_NE(m.find(":1:"), std::string::npos) << m;
}

/// The message load_road_table(path) throws ("" if it loads).
std::string load_error(const std::string& path) {
  try {
    (void)load_road_table(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TableRoad, MissingFileIsAClearError) {
  const std::string path = (fs::temp_directory_path() / "hil_road_does_not_exist.csv").string();
  const std::string m = load_error(path);
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
}

TEST(TableRoad, DirectoryIsNamedAsADirectory) {
  const std::string path = fs::temp_directory_path().string();
  const std::string m = load_error(path);
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("is a directory"), std::string::npos) << m;
}

TEST(TableRoad, FactoryLoadsTheFile) {
  const TempCsv f("factory", "t,z_r\n0,0\n1,0.02\n");
  RoadParams p;
  p.type = RoadType::table;
  p.table.file = f.path();
  const auto r = make_road(p);
  EXPECT_DOUBLE_EQ(r->sample(0.25).z_r_m, 0.005);
  EXPECT_DOUBLE_EQ(r->sample(0.25).dz_r_mps, 0.02);
}

TEST(TableRoad, InMemoryRowsAreCheckedToo) {
  EXPECT_THROW(TableRoad({0.0}, {0.0}, "mem"), std::invalid_argument);
  EXPECT_THROW(TableRoad({0.0, 1.0}, {0.0}, "mem"), std::invalid_argument);
  EXPECT_THROW(TableRoad({0.0, 0.0}, {0.0, 1.0}, "mem"), std::invalid_argument);
  try {
    TableRoad bad({0.0, 1.0, 2.0}, {0.0, 1.0, std::numeric_limits<double>::quiet_NaN()}, "mem");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mem: row 3"), std::string::npos) << e.what();
  }
}

TEST(TableRoad, SampleDoesNotAllocate) {
  std::vector<double> t;
  std::vector<double> z;
  for (int i = 0; i < 1000; ++i) {
    t.push_back(0.01 * i);
    z.push_back(0.001 * (i % 7));
  }
  const TableRoad r(t, z, "mem");
  double sink = 0.0;
  const std::size_t before = test::allocation_count();
  for (double s = -1.0; s < 11.0; s += 0.0003) sink += r.sample(s).z_r_m;
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace hil::road
