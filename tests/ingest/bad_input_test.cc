// The bad-input corpus: each broken file must give a DataError naming the file and the line
// (text formats) or the variable (.mat), never a crash, a silent partial read or a wrong value.
#include <fstream>

#include "ingest/fixtures.h"
#include "ingest/mat_fixtures.h"
#include "ingest/read_recording.h"

namespace bt::ingest {
namespace {

using testing::ExpectDataError;
using testing::TempDir;
using testing::WriteText;

const std::string kXjtuHeader = "Horizontal_vibration_signals,Vertical_vibration_signals\n";

class BadInput : public ::testing::Test {
 protected:
  // Writes `text` as `name` and expects reading it as `format` to fail naming the file + parts.
  void ExpectTextRejected(const std::string& name, const std::string& text, Format format,
                          std::initializer_list<std::string> parts) {
    const auto file = dir_ / name;
    WriteText(file, text);
    ExpectDataError([&] { ReadRecording(file, format); }, {name});
    ExpectDataError([&] { ReadRecording(file, format); }, parts);
  }
  TempDir dir_;
};

TEST_F(BadInput, EmptyFile) { ExpectTextRejected("1.csv", "", Format::kXjtu, {"empty"}); }

TEST_F(BadInput, HeaderOnly) {
  ExpectTextRejected("2.csv", kXjtuHeader, Format::kXjtu, {"header only", "line 2"});
}

TEST_F(BadInput, HeaderOnlyCrlfWithTrailingBlankLines) {
  ExpectTextRejected("3.csv", "Horizontal_vibration_signals,Vertical_vibration_signals\r\n\r\n\r\n",
                     Format::kXjtu, {"header only"});
}

TEST_F(BadInput, NonNumericCell) {
  ExpectTextRejected("4.csv", kXjtuHeader + "0.1,0.2\n0.3,0.4\n0.5,abc\n", Format::kXjtu,
                     {"line 4", "column 2", "abc"});
}

TEST_F(BadInput, NumberWithTrailingJunk) {
  ExpectTextRejected("5.csv", kXjtuHeader + "0.1,0.2\n0.3x,0.4\n", Format::kXjtu,
                     {"line 3", "column 1", "0.3x"});
}

TEST_F(BadInput, TooManyColumns) {
  ExpectTextRejected("6.csv", kXjtuHeader + "0.1,0.2\n0.3,0.4,0.5\n", Format::kXjtu,
                     {"line 3", "column 3"});
}

TEST_F(BadInput, TooFewColumns) {
  ExpectTextRejected("7.csv", kXjtuHeader + "0.1,0.2\n0.3\n", Format::kXjtu,
                     {"line 3", "expected 2"});
}

TEST_F(BadInput, EmptyCell) {
  ExpectTextRejected("8.csv", kXjtuHeader + "0.1,0.2\n,0.4\n", Format::kXjtu,
                     {"line 3", "column 1", "empty cell"});
}

TEST_F(BadInput, NanValue) {
  ExpectTextRejected("9.csv", kXjtuHeader + "0.1,0.2\n0.3,nan\n", Format::kXjtu,
                     {"line 3", "column 2", "not finite"});
}

TEST_F(BadInput, InfValue) {
  ExpectTextRejected("10.csv", kXjtuHeader + "-inf,0.2\n", Format::kXjtu,
                     {"line 2", "column 1", "not finite"});
}

TEST_F(BadInput, OverflowIsInf) {
  ExpectTextRejected("11.csv", kXjtuHeader + "1e999,0.2\n", Format::kXjtu,
                     {"line 2", "not finite"});
}

TEST_F(BadInput, BlankLineInsideData) {
  ExpectTextRejected("12.csv", kXjtuHeader + "0.1,0.2\n\n0.3,0.4\n", Format::kXjtu,
                     {"line 3", "blank line"});
}

TEST_F(BadInput, WrongHeader) {
  ExpectTextRejected("13.csv", "a,b\n0.1,0.2\n", Format::kXjtu,
                     {"line 1", "Horizontal_vibration_signals"});
}

TEST_F(BadInput, MissingHeaderIsNamed) {
  ExpectTextRejected("14.csv", "0.1,0.2\n0.3,0.4\n", Format::kXjtu, {"line 1", "header"});
}

TEST_F(BadInput, SemicolonsInXjtu) {
  ExpectTextRejected("15.csv", kXjtuHeader + "0.1;0.2\n", Format::kXjtu, {"line 2", "expected 2"});
}

// Accepted variants: a UTF-8 BOM, and ';' in FEMTO files.
TEST_F(BadInput, Utf8BomAndFemtoSemicolonsAreAccepted) {
  WriteText(dir_ / "16.csv", "\xEF\xBB\xBF" + kXjtuHeader + "0.1,0.2\n");
  EXPECT_EQ(ReadRecording(dir_ / "16.csv", Format::kXjtu).channels[1].samples.front(), 0.2);
  WriteText(dir_ / "acc_00001.csv",
            "\xEF\xBB\xBF"
            "8;47;5;1.9691e+05;0.05;-0.253\n");
  EXPECT_EQ(ReadRecording(dir_ / "acc_00001.csv", Format::kFemto).channels[1].samples.front(),
            -0.253);
}

TEST_F(BadInput, Utf16WithBom) {
  std::string text = "\xFF\xFE";
  for (char c : kXjtuHeader) {
    text += c;
    text += '\0';
  }
  ExpectTextRejected("17.csv", text, Format::kXjtu, {"UTF-16"});
}

TEST_F(BadInput, Utf16WithoutBom) {
  std::string text;
  for (char c : kXjtuHeader) {
    text += c;
    text += '\0';
  }
  ExpectTextRejected("18.csv", text, Format::kXjtu, {"NUL byte"});
}

TEST_F(BadInput, FemtoWrongColumnCount) {
  ExpectTextRejected("acc_00002.csv", "8,47,5,0.05,-0.253\n", Format::kFemto,
                     {"line 1", "expected 6"});
}

TEST_F(BadInput, FemtoClockOutOfRange) {
  ExpectTextRejected("acc_00003.csv", "25,47,5,1,0.05,-0.253\n", Format::kFemto,
                     {"line 1", "clock"});
}

TEST_F(BadInput, FemtoMixedSeparators) {
  ExpectTextRejected("acc_00004.csv", "8,47,5,1,0.05,-0.253\n8;47;5;1;0.05;-0.253\n",
                     Format::kFemto, {"line 2", "column 1"});
}

TEST_F(BadInput, ImsWrongChannelCount) {
  ExpectTextRejected("2004.02.12.10.32.39", "0.1\t0.2\t0.3\n", Format::kIms,
                     {"line 1", "expected 4 or 8"});
}

TEST_F(BadInput, ImsNonNumeric) {
  ExpectTextRejected("2004.02.12.10.42.39", "0.1\t0.2\t0.3\t0.4\n0.1\t0.2\t--\t0.4\n", Format::kIms,
                     {"line 2", "column 3"});
}

TEST_F(BadInput, MaxRowsRefused) {
  WriteText(dir_ / "19.csv", kXjtuHeader + "1,2\n3,4\n5,6\n");
  ReadOptions o;
  o.max_rows = 2;
  ExpectDataError([&] { ReadRecording(dir_ / "19.csv", Format::kXjtu, o); },
                  {"19.csv", "max_rows"});
  o.max_rows = 3;
  EXPECT_EQ(ReadRecording(dir_ / "19.csv", Format::kXjtu, o).num_samples(), 3u);
}

TEST_F(BadInput, MissingFile) {
  ExpectDataError([&] { ReadRecording(dir_ / "nope.csv", Format::kXjtu); }, {"nope.csv"});
  ExpectDataError([&] { ReadRecording(dir_ / "nope.mat", Format::kCwru); },
                  {"nope.mat", "does not exist"});
}

// --- run folders ---

TEST_F(BadInput, FolderWithoutSnapshots) {
  WriteText(dir_ / "run/readme.txt", "nothing here");
  ExpectDataError([&] { MakeReader(Format::kXjtu)->ListRun(dir_ / "run"); },
                  {"run", "no snapshot files"});
  ExpectDataError([&] { MakeReader(Format::kFemto)->ListRun(dir_ / "run"); }, {"run", "acc_"});
  ExpectDataError([&] { MakeReader(Format::kIms)->ListRun(dir_ / "run"); }, {"run", "YYYY"});
}

TEST_F(BadInput, MissingFolder) {
  ExpectDataError([&] { MakeReader(Format::kXjtu)->ListRun(dir_ / "absent"); },
                  {"absent", "does not exist"});
}

TEST_F(BadInput, DuplicateSnapshotNumbers) {
  WriteText(dir_ / "dup/5.csv", kXjtuHeader + "1,2\n");
  WriteText(dir_ / "dup/05.csv", kXjtuHeader + "1,2\n");
  ExpectDataError([&] { MakeReader(Format::kXjtu)->ListRun(dir_ / "dup"); },
                  {"'05.csv' and '5.csv'", "number 5"});
  WriteText(dir_ / "fdup/acc_00001.csv", "1,2,3,4,5,6\n");
  WriteText(dir_ / "fdup/acc_1.csv", "1,2,3,4,5,6\n");
  ExpectDataError([&] { MakeReader(Format::kFemto)->ListRun(dir_ / "fdup"); },
                  {"acc_00001.csv", "acc_1.csv"});
}

// --- .mat files ---

std::string ReadBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteCwru(const std::filesystem::path& p, std::size_t n = 100) {
  auto mat = testing::CreateMat(p);
  testing::WriteColumn(mat.get(), "X105_DE_time", testing::Samples(n, 1));
  testing::WriteColumn(mat.get(), "X105_FE_time", testing::Samples(n, 2));
  testing::WriteColumn(mat.get(), "X105RPM", {1797});
}

TEST_F(BadInput, TruncatedMat) {
  WriteCwru(dir_ / "full/105.mat", 1000);
  const std::string bytes = ReadBytes(dir_ / "full/105.mat");
  WriteText(dir_ / "105.mat", bytes.substr(0, bytes.size() / 2));
  ExpectDataError([&] { ReadRecording(dir_ / "105.mat", Format::kCwru); },
                  {"105.mat", "truncated"});
  WriteText(dir_ / "106.mat", bytes.substr(0, 100));  // Inside the 128-byte header.
  ExpectDataError([&] { ReadRecording(dir_ / "106.mat", Format::kCwru); },
                  {"106.mat", "128-byte header"});
}

TEST_F(BadInput, EmptyMat) {
  WriteText(dir_ / "107.mat", "");
  ExpectDataError([&] { ReadRecording(dir_ / "107.mat", Format::kCwru); }, {"107.mat", "empty"});
}

TEST_F(BadInput, TextFileNamedMat) {
  WriteText(dir_ / "108.mat", "hello, this is not MATLAB\n");
  ExpectDataError([&] { ReadRecording(dir_ / "108.mat", Format::kCwru); },
                  {"108.mat", "not a MATLAB v5"});
}

TEST_F(BadInput, Mat73Hdf5) {
  // A v7.3 file: 128-byte text header with version 0x0200, then HDF5 at offset 512.
  std::string head =
      "MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2024 HDF5 schema "
      "1.00 .";
  head.resize(116, ' ');
  head += std::string(8, '\0');
  head += std::string("\x00\x02", 2) + "IM";
  std::string bytes =
      head + std::string(512 - 128, '\0') + "\x89HDF\r\n\x1a\n" + std::string(64, '\0');
  WriteText(dir_ / "109.mat", bytes);
  ExpectDataError([&] { ReadRecording(dir_ / "109.mat", Format::kCwru); },
                  {"109.mat", "v7.3", "HDF5"});
}

TEST_F(BadInput, MissingChannelVariables) {
  {
    auto mat = testing::CreateMat(dir_ / "110.mat");
    testing::WriteColumn(mat.get(), "X110RPM", {1797});
  }
  ExpectDataError([&] { ReadRecording(dir_ / "110.mat", Format::kCwru); },
                  {"110.mat", "X<nnn>_DE_time", "X110RPM"});
}

TEST_F(BadInput, MissingRequestedChannel) {
  WriteCwru(dir_ / "105.mat");
  ReadOptions o;
  o.channel = "BA";
  ExpectDataError([&] { ReadRecording(dir_ / "105.mat", Format::kCwru, o); },
                  {"105.mat", "X105_BA_time"});
}

TEST_F(BadInput, WrongVariableClass) {
  {
    auto mat = testing::CreateMat(dir_ / "111.mat");
    testing::WriteVar(mat.get(), testing::CharVar("X111_DE_time", "abc"));
  }
  ExpectDataError([&] { ReadRecording(dir_ / "111.mat", Format::kCwru); },
                  {"111.mat", "X111_DE_time", "char"});
}

TEST_F(BadInput, WrongVariableShape) {
  {
    auto mat = testing::CreateMat(dir_ / "112.mat");
    testing::WriteVar(mat.get(),
                      testing::DoubleVar("X112_DE_time", std::vector<double>(30, 1.0), 10, 3));
  }
  ExpectDataError([&] { ReadRecording(dir_ / "112.mat", Format::kCwru); },
                  {"112.mat", "X112_DE_time", "10x3"});
}

TEST_F(BadInput, RpmNotScalar) {
  {
    auto mat = testing::CreateMat(dir_ / "113.mat");
    testing::WriteColumn(mat.get(), "X113_DE_time", {1, 2, 3});
    testing::WriteColumn(mat.get(), "X113RPM", {1797, 1798});
  }
  ExpectDataError([&] { ReadRecording(dir_ / "113.mat", Format::kCwru); },
                  {"113.mat", "X113RPM", "scalar"});
}

TEST_F(BadInput, NanInMat) {
  {
    auto mat = testing::CreateMat(dir_ / "114.mat");
    testing::WriteColumn(mat.get(), "X114_DE_time", {1, 2, std::nan(""), 4});
  }
  ExpectDataError([&] { ReadRecording(dir_ / "114.mat", Format::kCwru); },
                  {"114.mat", "X114_DE_time", "element 3"});
}

TEST_F(BadInput, ChannelLengthsDiffer) {
  {
    auto mat = testing::CreateMat(dir_ / "115.mat");
    testing::WriteColumn(mat.get(), "X115_DE_time", {1, 2, 3});
    testing::WriteColumn(mat.get(), "X115_FE_time", {1, 2});
  }
  ExpectDataError([&] { ReadRecording(dir_ / "115.mat", Format::kCwru); },
                  {"115.mat", "X115_FE_time", "X115_DE_time"});
}

TEST_F(BadInput, AmbiguousVariableSets) {
  {
    auto mat = testing::CreateMat(dir_ / "116.mat");
    testing::WriteColumn(mat.get(), "X200_DE_time", {1, 2, 3});
    testing::WriteColumn(mat.get(), "X201_DE_time", {1, 2, 3});
  }
  ExpectDataError([&] { ReadRecording(dir_ / "116.mat", Format::kCwru); },
                  {"116.mat", "X200_DE_time", "X116"});
}

TEST_F(BadInput, PaderbornMissingChannel) {
  auto channels = testing::PaderbornChannels(160);
  channels.pop_back();  // No vibration_1.
  testing::WritePaderborn(dir_ / "N15_M07_F10_KA01_1.mat", channels);
  ExpectDataError([&] { ReadRecording(dir_ / "N15_M07_F10_KA01_1.mat", Format::kPaderborn); },
                  {"N15_M07_F10_KA01_1.mat", "N15_M07_F10_KA01_1.Y", "vibration_1"});
}

TEST_F(BadInput, PaderbornNotAStruct) {
  {
    auto mat = testing::CreateMat(dir_ / "N15_M07_F10_KA01_2.mat");
    testing::WriteColumn(mat.get(), "N15_M07_F10_KA01_2", {1, 2});
  }
  ExpectDataError([&] { ReadRecording(dir_ / "N15_M07_F10_KA01_2.mat", Format::kPaderborn); },
                  {"N15_M07_F10_KA01_2.mat", "variable 'N15_M07_F10_KA01_2'", "struct"});
}

TEST_F(BadInput, PaderbornChannelDataWrongType) {
  // vibration_1 whose Data is text.
  {
    auto mat = testing::CreateMat(dir_ / "N15_M07_F10_KA01_4.mat");
    const char* top_fields[] = {"Info", "X", "Y", "Description"};
    const char* ch_fields[] = {"Name", "Type", "Data", "Unit", "Raster"};
    std::size_t one[2] = {1, 1};
    matvar_t* top = Mat_VarCreateStruct("N15_M07_F10_KA01_4", 2, one, top_fields, 4);
    matvar_t* y = Mat_VarCreateStruct("Y", 2, one, ch_fields, 5);
    Mat_VarSetStructFieldByName(y, "Name", 0, testing::CharVar("Name", "vibration_1"));
    Mat_VarSetStructFieldByName(y, "Data", 0, testing::CharVar("Data", "oops"));
    Mat_VarSetStructFieldByName(top, "Y", 0, y);
    testing::WriteVar(mat.get(), top);
  }
  ExpectDataError([&] { ReadRecording(dir_ / "N15_M07_F10_KA01_4.mat", Format::kPaderborn); },
                  {"N15_M07_F10_KA01_4.mat", "N15_M07_F10_KA01_4.Y(1).Data", "char"});
}

TEST_F(BadInput, PaderbornMissingY) {
  {
    auto mat = testing::CreateMat(dir_ / "N15_M07_F10_KA01_5.mat");
    const char* fields[] = {"Info", "X"};
    std::size_t one[2] = {1, 1};
    matvar_t* top = Mat_VarCreateStruct("N15_M07_F10_KA01_5", 2, one, fields, 2);
    testing::WriteVar(mat.get(), top);
  }
  ExpectDataError([&] { ReadRecording(dir_ / "N15_M07_F10_KA01_5.mat", Format::kPaderborn); },
                  {"N15_M07_F10_KA01_5.mat", "no field 'Y'"});
}

}  // namespace
}  // namespace bt::ingest
