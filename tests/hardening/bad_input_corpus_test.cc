// The bad-input corpus (issue 7, docs/reliability.md): each case is a malformed input of one
// format, written at test time, with the exit code and the message parts it must produce.
//
// Every case runs twice: through the library entry point the CLI uses (so the corpus checks
// something before the CLIs exist), and through the CLI itself, which must exit with the named
// code, print a message naming the file (and line or variable) on stderr, and leave no output
// file behind. CLI cases skip, saying so, while that CLI is not built.
#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>  // Before ingest/mat_fixtures.h, which uses std::sin without it.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "hardening/hardening_util.h"
#include "hardening/mat5_builder.h"
#include "ingest/mat_fixtures.h"
#include "ingest/read_recording.h"
#include "ingest/write_recording.h"
#include "twin/twin_parameters_json.h"
#ifdef BT_HAVE_CALIBRATE
#include "calibrate/calibration_json.h"
#endif

namespace bt::hardening {
namespace {

namespace mt = bt::ingest::testing;

enum class Tool { kFeatures, kCalibrateFolder, kSimulateParams, kGenerateFrom };

const char* ToolName(Tool t) {
  switch (t) {
    case Tool::kFeatures:
      return "features";
    case Tool::kCalibrateFolder:
      return "calibrate";
    case Tool::kSimulateParams:
      return "simulate";
    case Tool::kGenerateFrom:
      return "generate";
  }
  return "?";
}

struct BadInput {
  std::string name;
  Tool tool;
  std::string format;  ///< Reader format for features/calibrate.
  std::string input;   ///< File or folder given to the tool, relative to the case folder.
  std::function<void(const fs::path& input)> write;
  int exit_code;                       ///< 3 DataError, 2 ConfigError.
  std::vector<std::string> must_name;  ///< "{file}" stands for the input's full path.
};

// ---------------------------------------------------------------------------------------------
// Fixture text.

// gtest prints the case name instead of the struct's bytes.
void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

const std::string kXjtuHeader = "Horizontal_vibration_signals,Vertical_vibration_signals";

std::string XjtuText(int rows, const std::string& eol = "\n") {
  std::string s = kXjtuHeader + eol;
  for (int i = 0; i < rows; ++i)
    s += std::to_string(0.01 * i - 0.3) + "," + std::to_string(0.2 - 0.005 * i) + eol;
  return s;
}

std::string FemtoText(int rows, char sep = ',') {
  std::string s;
  for (int i = 0; i < rows; ++i) {
    for (const std::string& f :
         {std::string("9"), std::string("39"), std::string("39"), std::to_string(65664 + 39 * i),
          std::to_string(0.1 + 0.001 * i), std::to_string(-0.2 + 0.001 * i)})
      s += f + sep;
    s.back() = '\n';
  }
  return s;
}

std::string ImsText(int rows, int cols, const std::string& eol = "\n") {
  std::string s;
  for (int i = 0; i < rows; ++i) {
    for (int c = 0; c < cols; ++c)
      s += (c ? "\t" : "") + std::to_string(-0.05 + 0.01 * c + 0.001 * i);
    s += eol;
  }
  return s;
}

std::string Utf16Le(const std::string& ascii, bool bom) {
  std::string s = bom ? std::string("\xFF\xFE") : std::string();
  for (char c : ascii) {
    s.push_back(c);
    s.push_back('\0');
  }
  return s;
}

// Replaces line `line` (1-based) of `text`.
std::string WithLine(const std::string& text, int line, const std::string& replacement) {
  std::size_t start = 0;
  for (int i = 1; i < line; ++i) start = text.find('\n', start) + 1;
  const std::size_t end = text.find('\n', start);
  return text.substr(0, start) + replacement + text.substr(end);
}

std::function<void(const fs::path&)> Text(std::string bytes) {
  return [bytes](const fs::path& p) { WriteBytes(p, bytes); };
}

// A valid CWRU file, then `extra` writes more variables.
std::function<void(const fs::path&)> CwruMat(const std::function<void(mat_t*)>& vars) {
  return [vars](const fs::path& p) {
    auto mat = mt::CreateMat(p);
    vars(mat.get());
  };
}

std::vector<double> Ramp(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = 0.01 * static_cast<double>(i % 17) - 0.08;
  return v;
}

std::string TwinParamsText(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j;
  bt::twin::to_json(j, bt::twin::DefaultTwinParameters("6205"));
  edit(j);
  return j.dump(2);
}

// ---------------------------------------------------------------------------------------------
// The corpus.

std::vector<BadInput> Corpus() {
  const std::string xjtu = "35Hz12kN/Bearing1_1/5.csv";
  const std::string femto = "Bearing1_1/acc_00001.csv";
  const std::string ims = "2nd_test/2004.02.12.10.32.39";
  const std::string cwru = "cwru/105.mat";
  const std::string pad = "paderborn/N15_M07_F10_KA01_1.mat";
  std::vector<BadInput> c;
  auto add = [&](BadInput b) { c.push_back(std::move(b)); };

  // --- Text encodings and layouts -------------------------------------------------------------
  add({"XjtuUtf16WithBom",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(Utf16Le(XjtuText(4), true)),
       3,
       {"{file}", "UTF-16"}});
  add({"XjtuUtf16NoBom",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(Utf16Le(XjtuText(4), false)),
       3,
       {"{file}", "NUL byte"}});
  add({"XjtuUtf32",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(std::string("\xFF\xFE\0\0H\0\0\0", 8)),
       3,
       {"{file}", "UTF-32"}});
  add({"XjtuBomCrlfBadCell",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text("\xEF\xBB\xBF" + WithLine(XjtuText(6, "\r\n"), 4, "0.1,x7\r")),
       3,
       {"{file}", "line 4, column 2", "x7"}});
  add({"XjtuSemicolons",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text("Horizontal_vibration_signals;Vertical_vibration_signals\n0.1;0.2\n0.3;0.4\n"),
       3,
       {"{file}", "line 2", "found 1 columns, expected 2"}});
  add({"XjtuWrongHeader",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(WithLine(XjtuText(3), 1, "acc_x,acc_y")),
       3,
       {"{file}", "line 1, column 1", "header"}});
  add({"XjtuHeaderOnly",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(kXjtuHeader + "\n"),
       3,
       {"{file}", "header only"}});
  add({"XjtuEmptyFile", Tool::kFeatures, "xjtu", xjtu, Text(""), 3, {"{file}", "empty"}});
  add({"XjtuNaN",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(WithLine(XjtuText(5), 3, "nan,0.1")),
       3,
       {"{file}", "line 3, column 1"}});
  add({"XjtuInf",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(WithLine(XjtuText(5), 5, "0.1,1e999")),
       3,
       {"{file}", "line 5, column 2", "not finite"}});
  add({"XjtuEmptyCell",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(WithLine(XjtuText(5), 2, "0.1,")),
       3,
       {"{file}", "line 2, column 2", "empty cell"}});
  add({"XjtuBlankLineInside",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(WithLine(XjtuText(5), 3, "")),
       3,
       {"{file}", "line 3", "blank line"}});
  add({"XjtuTooManyColumns",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(WithLine(XjtuText(5), 4, "0.1,0.2,0.3")),
       3,
       {"{file}", "line 4, column 3", "too many columns"}});
  add({"XjtuBinary",
       Tool::kFeatures,
       "xjtu",
       xjtu,
       Text(std::string("\x7f"
                        "ELF\x02\x01\x01\0\0\0",
                        10)),
       3,
       {"{file}", "NUL byte"}});
  add({"FemtoMixedSeparators",
       Tool::kFeatures,
       "femto",
       femto,
       Text(WithLine(FemtoText(4), 2, "9;39;39;65703;0.1;0.2")),
       3,
       {"{file}", "line 2"}});
  add({"FemtoSemicolonBadValue",
       Tool::kFeatures,
       "femto",
       femto,
       Text(WithLine(FemtoText(4, ';'), 3, "9;39;39;65742;0,25;0.1")),
       3,
       {"{file}", "line 3, column 5"}});
  add({"FemtoClockOutOfRange",
       Tool::kFeatures,
       "femto",
       femto,
       Text(WithLine(FemtoText(4), 1, "25,39,39,65664,0.1,0.2")),
       3,
       {"{file}", "line 1", "clock"}});
  add({"FemtoFiveColumns",
       Tool::kFeatures,
       "femto",
       femto,
       Text("9,39,39,65664,0.1\n9,39,39,65703,0.2\n"),
       3,
       {"{file}", "line 1", "found 5 columns, expected 6"}});
  add({"ImsThreeColumns",
       Tool::kFeatures,
       "ims",
       ims,
       Text(ImsText(4, 3)),
       3,
       {"{file}", "line 1", "expected 4 or 8"}});
  add({"ImsCrlfBadCell",
       Tool::kFeatures,
       "ims",
       ims,
       Text(WithLine(ImsText(5, 4, "\r\n"), 2, "0.1\t0.2\t-\t0.4\r")),
       3,
       {"{file}", "line 2, column 3"}});

  // --- .mat files ----------------------------------------------------------------------------
  add({"MatV73Hdf5",
       Tool::kFeatures,
       "cwru",
       cwru,
       Text(Mat73File()),
       3,
       {"{file}", "v7.3", "-v7"}});
  add({"MatNotAMatFile",
       Tool::kFeatures,
       "cwru",
       cwru,
       Text(XjtuText(3)),
       3,
       {"{file}", "not a MATLAB v5"}});
  add({"MatTruncated",
       Tool::kFeatures,
       "cwru",
       cwru,
       [](const fs::path& p) {
         {
           auto mat = mt::CreateMat(p);
           mt::WriteColumn(mat.get(), "X105_DE_time", Ramp(400));
         }
         const std::string bytes = ReadBytes(p);
         WriteBytes(p, bytes.substr(0, bytes.size() / 2));
       },
       3,
       {"{file}", "truncated"}});
  add({"CwruWrongClass",
       Tool::kFeatures,
       "cwru",
       cwru,
       CwruMat([](mat_t* m) { mt::WriteVar(m, mt::CharVar("X105_DE_time", "not samples")); }),
       3,
       {"{file}", "X105_DE_time", "class char"}});
  add({"CwruMatrixNotVector",
       Tool::kFeatures,
       "cwru",
       cwru,
       CwruMat([](mat_t* m) { mt::WriteVar(m, mt::DoubleVar("X105_DE_time", Ramp(12), 4, 3)); }),
       3,
       {"{file}", "X105_DE_time", "shape 4x3"}});
  add({"CwruComplex",
       Tool::kFeatures,
       "cwru",
       cwru,
       CwruMat([](mat_t* m) {
         std::vector<double> re = Ramp(8), im = Ramp(8);
         mat_complex_split_t z{re.data(), im.data()};
         std::size_t dims[2] = {8, 1};
         mt::WriteVar(m, Mat_VarCreate("X105_DE_time", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &z,
                                       MAT_F_COMPLEX));
       }),
       3,
       {"{file}", "X105_DE_time", "complex"}});
  add({"CwruNoChannelVariables",
       Tool::kFeatures,
       "cwru",
       cwru,
       CwruMat([](mat_t* m) { mt::WriteColumn(m, "vibration", Ramp(8)); }),
       3,
       {"{file}", "X<nnn>_DE_time", "vibration"}});
  add({"CwruRpmNotScalar",
       Tool::kFeatures,
       "cwru",
       cwru,
       CwruMat([](mat_t* m) {
         mt::WriteColumn(m, "X105_DE_time", Ramp(16));
         mt::WriteVar(m, mt::DoubleVar("X105RPM", {1797, 1797}, 1, 2));
       }),
       3,
       {"{file}", "X105RPM", "scalar"}});
  add({"CwruNaNSample",
       Tool::kFeatures,
       "cwru",
       cwru,
       CwruMat([](mat_t* m) {
         auto v = Ramp(16);
         v[6] = std::nan("");
         mt::WriteColumn(m, "X105_DE_time", v);
       }),
       3,
       {"{file}", "X105_DE_time", "element 7", "not finite"}});
  add({"CwruChannelsOfDifferentLength",
       Tool::kFeatures,
       "cwru",
       cwru,
       CwruMat([](mat_t* m) {
         mt::WriteColumn(m, "X105_DE_time", Ramp(16));
         mt::WriteColumn(m, "X105_FE_time", Ramp(15));
       }),
       3,
       {"{file}", "X105_FE_time", "15 samples"}});
  add({"CwruAbsurdDimensions",
       Tool::kFeatures,
       "cwru",
       cwru,
       Text(Mat5Header() + Mat5Double("X105_DE_time", {0x7fffffff, 1}, {0.25})),
       3,
       {"{file}", "X105_DE_time", "2147483647x1"}});
  add({"PaderbornAbsurdStructArray",
       Tool::kFeatures,
       "paderborn",
       pad,
       Text(Mat5Header() + Mat5Struct("N15_M07_F10_KA01_1", {1, 1}, {"Y"},
                                      {Mat5Struct("Y", {1, 0x7fffffff}, {"Name", "Data"}, {})})),
       3,
       {"{file}", "N15_M07_F10_KA01_1.Y", "1x2147483647"}});
  add({"PaderbornMissingVibration",
       Tool::kFeatures,
       "paderborn",
       pad,
       [](const fs::path& p) {
         auto ch = mt::PaderbornChannels(64);
         ch.pop_back();  // vibration_1 is the last one.
         mt::WritePaderborn(p, ch);
       },
       3,
       {"{file}", "N15_M07_F10_KA01_1.Y", "vibration_1"}});
  add({"PaderbornTopIsNotStruct",
       Tool::kFeatures,
       "paderborn",
       pad,
       CwruMat([](mat_t* m) { mt::WriteColumn(m, "N15_M07_F10_KA01_1", Ramp(8)); }),
       3,
       {"{file}", "N15_M07_F10_KA01_1", "1x1 struct"}});

  // --- Run folders ---------------------------------------------------------------------------
  add({"RunDuplicateSnapshotNumbers",
       Tool::kCalibrateFolder,
       "xjtu",
       "35Hz12kN/Bearing1_1",
       [](const fs::path& dir) {
         for (int n : {1, 2, 3, 4}) WriteBytes(dir / (std::to_string(n) + ".csv"), XjtuText(8));
         WriteBytes(dir / "05.csv", XjtuText(8));
         WriteBytes(dir / "5.csv", XjtuText(8));
       },
       3,
       {"05.csv", "5.csv", "snapshot number 5"}});
  add({"RunNoSnapshots",
       Tool::kCalibrateFolder,
       "xjtu",
       "35Hz12kN/Bearing1_1",
       [](const fs::path& dir) { WriteBytes(dir / "notes.txt", "no csv here\n"); },
       3,
       {"{file}", "no snapshot files"}});
  add({"RunBadSnapshotInside",
       Tool::kCalibrateFolder,
       "xjtu",
       "35Hz12kN/Bearing1_1",
       [](const fs::path& dir) {
         for (int n = 1; n <= 12; ++n)
           WriteBytes(dir / (std::to_string(n) + ".csv"),
                      n == 7 ? WithLine(XjtuText(8), 6, "0.1;0.2") : XjtuText(8));
       },
       3,
       {"7.csv", "line 6"}});

  // --- JSON ----------------------------------------------------------------------------------
  add({"ParamsWrongSchemaVersion",
       Tool::kSimulateParams,
       "",
       "params.json",
       Text(TwinParamsText([](nlohmann::json& j) { j["schema_version"] = 2; })),
       2,
       {"schema_version", "2"}});
  add({"ParamsUnknownKey",
       Tool::kSimulateParams,
       "",
       "params.json",
       Text(TwinParamsText([](nlohmann::json& j) { j["defect"]["depth_mm"] = 0.1; })),
       2,
       {"$.defect.depth_mm"}});
  add({"ParamsMissingKey",
       Tool::kSimulateParams,
       "",
       "params.json",
       Text(TwinParamsText([](nlohmann::json& j) { j.at("geometry").erase("num_balls"); })),
       2,
       {"$.geometry.num_balls"}});
  add({"ParamsOutOfRange",
       Tool::kSimulateParams,
       "",
       "params.json",
       Text(TwinParamsText([](nlohmann::json& j) { j["structure"]["shaft_mass_kg"] = -1.0; })),
       2,
       {"shaft_mass_kg"}});
  // get<int>() of a JSON float truncates 9.7 to 9, and of 1e30 is undefined behaviour (UBSan,
  // found while reviewing fuzz_twin_params_json): both must be ConfigErrors naming the key.
  add({"ParamsNumBallsFraction",
       Tool::kSimulateParams,
       "",
       "params.json",
       Text(TwinParamsText([](nlohmann::json& j) { j["geometry"]["num_balls"] = 9.7; })),
       2,
       {"num_balls"}});
  add({"ParamsNumBallsHuge",
       Tool::kSimulateParams,
       "",
       "params.json",
       Text(TwinParamsText([](nlohmann::json& j) { j["geometry"]["num_balls"] = 1e30; })),
       2,
       {"num_balls"}});
  add({"CalibrationWrongSchemaVersion",
       Tool::kGenerateFrom,
       "",
       "results/xjtu_2_5.json",
       Text(R"({"schema_version": "bearingtwin.calibration/0", "dataset": "xjtu"})"),
       3,
       {"{file}", "schema_version", "bearingtwin.calibration/0"}});
  add({"CalibrationNotJson",
       Tool::kGenerateFrom,
       "",
       "results/xjtu_2_5.json",
       Text("{\"schema_version\": \"bearingtwin.calibration/1\", "),
       3,
       {"{file}", "not valid JSON"}});
  add({"CalibrationUtf16",
       Tool::kGenerateFrom,
       "",
       "results/xjtu_2_5.json",
       Text(Utf16Le(R"({"schema_version": "bearingtwin.calibration/1"})", true)),
       3,
       {"{file}"}});
  // Found by fuzz_calibration_json: nlohmann's number overflow is an out_of_range, not a
  // parse_error, and escaped LoadCalibration as an internal error (exit 1).
  add({"CalibrationNumberOverflow",
       Tool::kGenerateFrom,
       "",
       "results/xjtu_2_5.json",
       Text(R"({"schema_version": "bearingtwin.calibration/1", "dataset": 1e999})"),
       3,
       {"{file}"}});
  add({"CalibrationNotAnObject",
       Tool::kGenerateFrom,
       "",
       "results/xjtu_2_5.json",
       Text("[1, 2, 3]\n"),
       3,
       {"{file}", "schema_version"}});
  return c;
}

std::string Expand(const std::string& part, const fs::path& input) {
  const auto pos = part.find("{file}");
  return pos == std::string::npos ? part
                                  : part.substr(0, pos) + input.string() + part.substr(pos + 6);
}

void ExpectMessage(const BadInput& b, const fs::path& input, const std::string& message) {
  for (const auto& part : b.must_name) {
    const std::string want = Expand(part, input);
    EXPECT_NE(message.find(want), std::string::npos) << "message lacks \"" << want << "\":\n"
                                                     << message;
  }
  EXPECT_EQ(message.find('\r'), std::string::npos) << "message quotes a raw CR:\n" << message;
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

// The library entry point each CLI calls rejects the input with the documented error class.
TEST_P(BadInputTest, LibraryRejectsWithNamedError) {
  const BadInput& b = GetParam();
  TempDir tmp;
  const fs::path input = tmp / b.input;
  b.write(input);
  int code = -1;
  std::string message;
  try {
    switch (b.tool) {
      case Tool::kFeatures:
        bt::ingest::ReadRecording(input, bt::ingest::ParseFormat(b.format));
        break;
      case Tool::kCalibrateFolder:
        bt::ingest::ForEachSnapshot(input, bt::ingest::ParseFormat(b.format), {},
                                    [](const bt::ingest::SnapshotRef&, bt::ingest::Recording&&) {});
        break;
      case Tool::kSimulateParams: {
        bt::twin::TwinParameters p;
        bt::twin::from_json(nlohmann::json::parse(ReadBytes(input)), p);
        break;
      }
      case Tool::kGenerateFrom:
#ifdef BT_HAVE_CALIBRATE
        bt::calibrate::LoadCalibration(input);
        break;
#else
        GTEST_SKIP() << "bt_calibrate is not built yet; LoadCalibration cannot be checked";
#endif
    }
  } catch (const bt::Error& e) {
    code = static_cast<int>(e.exit_code());
    message = e.what();
  }
  ASSERT_NE(code, -1) << b.name << ": the input was accepted";
  EXPECT_EQ(code, b.exit_code) << message;
  // Library messages of parameter files carry the key path; the CLI adds the file name.
  if (b.tool == Tool::kSimulateParams) {
    for (const auto& part : b.must_name)
      EXPECT_NE(message.find(part), std::string::npos) << message;
  } else {
    ExpectMessage(b, input, message);
  }
}

// The CLI exits with the named code, names the file on stderr and writes no output.
TEST_P(BadInputTest, CliRejectsAndLeavesNoOutput) {
  const BadInput& b = GetParam();
  const fs::path cli = CliPath(ToolName(b.tool));
  if (cli.empty())
    GTEST_SKIP() << "the '" << ToolName(b.tool) << "' CLI is not built yet (looked in BT_BIN_DIR)";
  TempDir tmp;
  const fs::path input = tmp / "in" / b.input;
  b.write(input);
  const fs::path out = tmp / "out";
  fs::create_directories(out);
  std::vector<std::string> argv = {cli.string()};
  switch (b.tool) {
    case Tool::kFeatures:
      argv.insert(argv.end(), {"--file", input.string(), "--format", b.format});
      if (HelpHasFlag(cli, "--out", tmp / "help"))
        argv.insert(argv.end(), {"--out", (out / "features.json").string()});
      break;
    case Tool::kCalibrateFolder:
      argv.insert(argv.end(),
                  {"--folder", input.string(), "--format", b.format, "--bearing", "uer204", "--rpm",
                   "2250", "--load", "11000", "--fault", "outer", "--out",
                   (out / "cal.json").string(), "--report", (out / "report").string(), "--quiet"});
      break;
    case Tool::kSimulateParams:
      argv.insert(argv.end(), {"--params", input.string(), "--out", (out / "sim.csv").string()});
      break;
    case Tool::kGenerateFrom:
      argv.insert(argv.end(), {"--from", input.string(), "--out", (out / "gen").string()});
      break;
  }
  const CliResult r = RunCli(argv, tmp / "log");
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "; stderr:\n" << r.err;
  EXPECT_EQ(r.exit_code, b.exit_code) << "stderr:\n" << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  ExpectMessage(b, input, r.err);
  if (b.tool == Tool::kSimulateParams) {
    EXPECT_NE(r.err.find(input.string()), std::string::npos)
        << "the message does not name the file:\n"
        << r.err;
  }
  EXPECT_TRUE(FilesUnder(out).empty()) << "left behind: " << *FilesUnder(out).begin();
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputTest, ::testing::ValuesIn(Corpus()),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return info.param.name;
                         });

// Each corpus case breaks one thing in an otherwise valid file: the unbroken files are read.
TEST(BadInputControls, UnbrokenFixturesAreAccepted) {
  TempDir tmp;
  using bt::ingest::Format;
  WriteBytes(tmp / "x/35Hz12kN/Bearing1_1/5.csv", "\xEF\xBB\xBF" + XjtuText(6, "\r\n"));
  EXPECT_EQ(
      bt::ingest::ReadRecording(tmp / "x/35Hz12kN/Bearing1_1/5.csv", Format::kXjtu).num_samples(),
      6u);
  WriteBytes(tmp / "f/Bearing1_1/acc_00001.csv", FemtoText(4, ';'));
  EXPECT_EQ(
      bt::ingest::ReadRecording(tmp / "f/Bearing1_1/acc_00001.csv", Format::kFemto).num_samples(),
      4u);
  WriteBytes(tmp / "i/2004.02.12.10.32.39", ImsText(5, 4, "\r\n"));
  EXPECT_EQ(bt::ingest::ReadRecording(tmp / "i/2004.02.12.10.32.39", Format::kIms).num_samples(),
            5u);
  {
    auto mat = mt::CreateMat(tmp / "c/105.mat");
    mt::WriteColumn(mat.get(), "X105_DE_time", Ramp(16));
    mt::WriteColumn(mat.get(), "X105_FE_time", Ramp(16));
  }
  EXPECT_EQ(bt::ingest::ReadRecording(tmp / "c/105.mat", Format::kCwru).channels.size(), 2u);
  // The byte-level builder writes files matio reads: a 3x1 double declared and held in full.
  WriteBytes(tmp / "c2/105.mat",
             Mat5Header() + Mat5Double("X105_DE_time", {3, 1}, {0.25, -0.5, 0.75}));
  EXPECT_EQ(bt::ingest::ReadRecording(tmp / "c2/105.mat", Format::kCwru).channels.at(0).samples,
            (std::vector<double>{0.25, -0.5, 0.75}));
  mt::WritePaderborn(tmp / "p/N15_M07_F10_KA01_1.mat", mt::PaderbornChannels(64));
  EXPECT_EQ(bt::ingest::ReadRecording(tmp / "p/N15_M07_F10_KA01_1.mat", Format::kPaderborn)
                .channels.size(),
            3u);
  bt::twin::TwinParameters p;
  EXPECT_NO_THROW(
      bt::twin::from_json(nlohmann::json::parse(TwinParamsText([](nlohmann::json&) {})), p));
}

// The corpus covers the classes the issue lists, across every format.
TEST(BadInputControls, CorpusIsLargeEnough) {
  const auto corpus = Corpus();
  EXPECT_GE(corpus.size(), 25u);
  std::set<std::string> formats;
  for (const auto& b : corpus) formats.insert(b.format.empty() ? ToolName(b.tool) : b.format);
  for (const char* f : {"xjtu", "femto", "ims", "cwru", "paderborn", "simulate", "generate"})
    EXPECT_TRUE(formats.count(f)) << f;
}

}  // namespace
}  // namespace bt::hardening
