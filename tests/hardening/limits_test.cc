// Input limits (issue 7, docs/reliability.md): inputs that would exhaust memory or time are
// refused with a DataError naming the file and the limit, before the large allocation.
#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>  // Before ingest/mat_fixtures.h, which uses std::sin without it.

#include <algorithm>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "common/error.h"
#include "hardening/hardening_util.h"
#include "hardening/mat5_builder.h"
#include "ingest/mat_fixtures.h"
#include "ingest/read_recording.h"

namespace bt::hardening {
namespace {

using bt::ingest::Format;
namespace mt = bt::ingest::testing;

std::string DataErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const bt::DataError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no DataError";
  return "";
}

std::string XjtuRows(std::size_t rows) {
  std::string s = "Horizontal_vibration_signals,Vertical_vibration_signals\n";
  for (std::size_t i = 0; i < rows; ++i) s += "0.125,-0.25\n";
  return s;
}

// ReadOptions::max_rows caps the rows of a text file; the message names the file and the option.
TEST(Limits, CsvRowsAboveMaxRowsAreRefused) {
  TempDir tmp;
  const fs::path f = tmp / "35Hz12kN/Bearing1_1/1.csv";
  WriteBytes(f, XjtuRows(1001));
  bt::ingest::ReadOptions o;
  o.max_rows = 1000;
  const std::string msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kXjtu, o); });
  EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("1001 rows"), std::string::npos) << msg;
  EXPECT_NE(msg.find("max_rows = 1000"), std::string::npos) << msg;
  o.max_rows = 1001;  // The limit itself is allowed.
  EXPECT_EQ(bt::ingest::ReadRecording(f, Format::kXjtu, o).num_samples(), 1001u);
}

// A file larger than max_rows rows can be is refused from its size, before it is read.
TEST(Limits, TextFileLargerThanTheRowBudgetIsRefusedBeforeReading) {
  TempDir tmp;
  const fs::path f = tmp / "35Hz12kN/Bearing1_1/1.csv";
  bt::ingest::ReadOptions o;
  o.max_rows = 10;  // Budget: 10 rows x 256 bytes + 1 MiB.
  WriteBytes(f, XjtuRows(1) + std::string((1u << 20) + 10 * 256, ' ') + "\n");
  const std::string msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kXjtu, o); });
  EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("bytes, more than"), std::string::npos) << msg;
}

// One very long line (here 4 MB of separators; the same holds for gigabytes) is refused with
// its line number instead of being split into millions of fields.
TEST(Limits, OverlongLineIsRefusedWithItsLineNumber) {
  TempDir tmp;
  for (const auto& [format, name, prefix] :
       {std::tuple{Format::kXjtu, "35Hz12kN/Bearing1_1/1.csv", XjtuRows(2)},
        std::tuple{Format::kFemto, "Bearing1_1/acc_00001.csv",
                   std::string("9,39,39,65664,0.1,0.2\n")},
        std::tuple{Format::kIms, "2nd_test/2004.02.12.10.32.39",
                   std::string("0.1\t0.2\t0.3\t0.4\n")}}) {
    const fs::path f = tmp / name;
    WriteBytes(f, prefix + std::string(4u << 20, format == Format::kIms ? '\t' : ',') + "\n");
    const Format fmt = format;  // clang 14 cannot capture a structured binding.
    const std::string msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, fmt); });
    EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
    const std::size_t line = std::count(prefix.begin(), prefix.end(), '\n') + 1;
    EXPECT_NE(msg.find("line " + std::to_string(line)), std::string::npos) << msg;
    EXPECT_NE(msg.find("bytes long"), std::string::npos) << msg;
  }
  // A header line is a line too.
  const fs::path h = tmp / "h/35Hz12kN/Bearing1_1/1.csv";
  WriteBytes(h, std::string(3u << 20, ',') + "\n0.1,0.2\n");
  const std::string msg = DataErrorOf([&] { bt::ingest::ReadRecording(h, Format::kXjtu); });
  EXPECT_NE(msg.find("line 1"), std::string::npos) << msg;
}

// ReadOptions::max_rows also caps the samples of a .mat variable.
TEST(Limits, MatVariableAboveMaxRowsIsRefused) {
  TempDir tmp;
  const fs::path f = tmp / "cwru/105.mat";
  {
    auto mat = mt::CreateMat(f);
    mt::WriteColumn(mat.get(), "X105_DE_time", std::vector<double>(5000, 0.5));
  }
  bt::ingest::ReadOptions o;
  o.max_rows = 4999;
  const std::string msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru, o); });
  EXPECT_NE(msg.find("X105_DE_time"), std::string::npos) << msg;
  EXPECT_NE(msg.find("max_rows = 4999"), std::string::npos) << msg;
}

// A .mat header declaring more elements than the file holds is refused before matio allocates
// for it (it would ask for 16 GB here; for a struct array, nelems x nfields pointers).
TEST(Limits, MatHeaderWithAbsurdDimensionsIsRefused) {
  TempDir tmp;
  const fs::path f = tmp / "cwru/105.mat";
  WriteBytes(f, Mat5Header() + Mat5Double("X105_DE_time", {0x7fffffff, 1}, {0.5}));
  std::string msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru); });
  EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("'X105_DE_time' declares 2147483647x1"), std::string::npos) << msg;
  // Dimensions whose product overflows 64 bits.
  WriteBytes(
      f, Mat5Header() + Mat5Double("X105_DE_time", {0x7fffffff, 0x7fffffff, 0x7fffffff}, {0.5}));
  msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru); });
  EXPECT_NE(msg.find("X105_DE_time"), std::string::npos) << msg;
  // Negative dimensions.
  WriteBytes(f, Mat5Header() + Mat5Double("X105_DE_time", {-3, 1}, {0.5}));
  msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru); });
  EXPECT_NE(msg.find("negative dimension"), std::string::npos) << msg;
  // An empty char array whose data element declares 528 MB (fuzz_paderborn_mat: matio read it,
  // 12 s and 550 MB per file).
  {
    std::string tag;
    PutLe32(&tag, 16);  // miUTF8
    PutLe32(&tag, 553648128);
    WriteBytes(f, Mat5Header() + Mat5Matrix(4, {1, 0}, "X105_DE_time", tag));
    msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru); });
    EXPECT_NE(msg.find("'X105_DE_time' has a data element that does not fit"), std::string::npos)
        << msg;
  }
  // Data stored as miCOMPRESSED inside a variable (fuzz_cwru_mat: matio then allocated 1.5 TB).
  WriteBytes(f, Mat5Header() +
                    Mat5Matrix(kMxDouble, {0x7fffffff, 1}, "X105_DE_time", Mat5Element(15, "")));
  msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru); });
  EXPECT_NE(msg.find("unknown MAT type 15"), std::string::npos) << msg;
  // A sparse array whose nzmax exceeds the file.
  {
    std::string flags;
    PutLe32(&flags, 5);  // mxSPARSE
    PutLe32(&flags, 0x40000000);
    const std::string content = Mat5Element(kMat5Uint32, flags) +
                                Mat5Element(kMat5Int32, Mat5Int32s({4, 4})) +
                                Mat5Element(kMat5Int8, "X105_DE_time");
    WriteBytes(f, Mat5Header() + Mat5Element(kMat5Matrix, content));
    msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru); });
    EXPECT_NE(msg.find("nzmax"), std::string::npos) << msg;
  }
  // A function handle (class 16) of 2^30 elements: matio allocates one pointer per element
  // (fuzz_cwru_mat in the CI smoke run, 2026-12-22: malloc of 8 GiB).
  WriteBytes(f, Mat5Header() + Mat5Matrix(16, {0x40000010, 1}, "X105_DE_time", ""));
  msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru); });
  EXPECT_NE(msg.find("'X105_DE_time' declares 1073741840x1"), std::string::npos) << msg;
  // A class byte that is no MATLAB class.
  WriteBytes(f, Mat5Header() + Mat5Matrix(99, {1, 1}, "X105_DE_time", ""));
  msg = DataErrorOf([&] { bt::ingest::ReadRecording(f, Format::kCwru); });
  EXPECT_NE(msg.find("unknown MATLAB array class 99"), std::string::npos) << msg;
  // A nested struct array: the message names the path.
  const fs::path p = tmp / "paderborn/N15_M07_F10_KA01_1.mat";
  WriteBytes(p, Mat5Header() + Mat5Struct("N15_M07_F10_KA01_1", {1, 1}, {"Y"},
                                          {Mat5Struct("Y", {1, 7}, {"Name", "Data"}, {})}));
  msg = DataErrorOf([&] { bt::ingest::ReadRecording(p, Format::kPaderborn); });
  EXPECT_NE(msg.find("'N15_M07_F10_KA01_1.Y' declares 1x7"), std::string::npos) << msg;
}

// The check accepts what MATLAB and matio really write, compressed or not: empty arrays, empty
// struct arrays with fields, cells, and the Paderborn layout.
TEST(Limits, MatStructureCheckAcceptsValidFiles) {
  TempDir tmp;
  for (auto compression : {MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB}) {
    const fs::path f = tmp / (compression == MAT_COMPRESSION_NONE ? "a/105.mat" : "b/105.mat");
    {
      auto mat = mt::CreateMat(f);
      std::vector<double> v(300, 0.25);
      std::size_t col[2] = {v.size(), 1}, empty[2] = {0, 0}, two[2] = {1, 2};
      matvar_t* de = Mat_VarCreate("X105_DE_time", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, col, v.data(), 0);
      Mat_VarWrite(mat.get(), de, compression);
      Mat_VarFree(de);
      matvar_t* e = Mat_VarCreate("nothing", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, empty, nullptr, 0);
      Mat_VarWrite(mat.get(), e, compression);
      Mat_VarFree(e);
      const char* fields[] = {"a", "b"};
      matvar_t* s = Mat_VarCreateStruct("empty_struct", 2, empty, fields, 2);
      Mat_VarWrite(mat.get(), s, compression);
      Mat_VarFree(s);
      matvar_t* cell = Mat_VarCreate("cells", MAT_C_CELL, MAT_T_CELL, 2, two, nullptr, 0);
      Mat_VarSetCell(cell, 0, mt::CharVar("", "text"));
      Mat_VarSetCell(cell, 1, mt::DoubleVar("", {1.0, 2.0}, 2, 1));
      Mat_VarWrite(mat.get(), cell, compression);
      Mat_VarFree(cell);
    }
    const auto r = bt::ingest::ReadRecording(f, Format::kCwru);
    EXPECT_EQ(r.num_samples(), 300u);
  }
  mt::WritePaderborn(tmp / "p/N15_M07_F10_KA01_1.mat", mt::PaderbornChannels(256));
  EXPECT_EQ(
      bt::ingest::ReadRecording(tmp / "p/N15_M07_F10_KA01_1.mat", Format::kPaderborn).num_samples(),
      256u);
}

}  // namespace
}  // namespace bt::hardening
