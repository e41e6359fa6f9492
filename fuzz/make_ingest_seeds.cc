// Writes the seed corpus of the reader fuzz targets: small valid files produced by bearingtwin's
// own writer (WriteRecording) and by matio (Paderborn), plus a few documented variants (CRLF,
// ';', UTF-8 BOM, zlib-compressed .mat). Never real dataset files.
//
//   bt_fuzz_ingest_seeds OUT_DIR     ->  OUT_DIR/fuzz_<reader>/<seed files>
#include <matio.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "ingest/write_recording.h"

namespace fs = std::filesystem;
using bt::ingest::Format;
using bt::ingest::Recording;

namespace {

std::vector<double> Wave(std::size_t n, double scale, double phase) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = scale * std::sin(0.37 * static_cast<double>(i) + phase) + 0.001 * i;
  return v;
}

Recording MakeRecording(const std::vector<std::string>& names, std::size_t n, double fs_hz) {
  Recording r;
  r.sample_rate_hz = fs_hz;
  r.condition.shaft_speed_hz = 29.95;
  for (std::size_t c = 0; c < names.size(); ++c)
    r.channels.push_back({names[c], "g", Wave(n, 0.1 * (c + 1), 0.5 * c)});
  return r;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Put(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string ToCrlf(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

std::string Replace(std::string s, char from, char to) {
  for (auto& c : s)
    if (c == from) c = to;
  return s;
}

matvar_t* Char(const char* name, const std::string& text) {
  std::size_t dims[2] = {1, text.size()};
  return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(text.data()), 0);
}

matvar_t* Row(const char* name, const std::vector<double>& data) {
  std::size_t dims[2] = {1, data.size()};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data.data()),
                       0);
}

// A Paderborn file: <stem> = struct {Info, X, Y, Description}, Y = 1xN {Name, Type, Data, Unit,
// Raster} (docs/data.md, Formats), written with matio directly (bearingtwin has no Paderborn
// writer).
void WritePaderborn(const fs::path& path, bool with_speed_force, matio_compression compression) {
  fs::create_directories(path.parent_path());
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  if (!mat) throw bt::IoError("cannot create " + path.string());
  const std::string stem = path.stem().string();
  struct Ch {
    const char* name;
    const char* unit;
    std::size_t n;
  };
  std::vector<Ch> chans = {
      {"phase_current_1", "A", 40}, {"phase_current_2", "A", 40}, {"vibration_1", "", 41}};
  if (with_speed_force) {
    chans.push_back({"speed", "rpm", 4});
    chans.push_back({"force", "kN", 4});
  }
  const char* fields[] = {"Name", "Type", "Data", "Unit", "Raster"};
  std::size_t ydims[2] = {1, chans.size()};
  matvar_t* y = Mat_VarCreateStruct("Y", 2, ydims, fields, 5);
  for (std::size_t i = 0; i < chans.size(); ++i) {
    const double base = std::string(chans[i].name) == "speed" ? 1500 : 1;
    std::vector<double> d = Wave(chans[i].n, 0.2, 0.1 * i);
    for (auto& x : d) x += base;
    Mat_VarSetStructFieldByName(y, "Name", i, Char("Name", chans[i].name));
    Mat_VarSetStructFieldByName(y, "Type", i, Char("Type", "Data"));
    Mat_VarSetStructFieldByName(y, "Data", i, Row("Data", d));
    Mat_VarSetStructFieldByName(y, "Unit", i, Char("Unit", chans[i].unit));
    Mat_VarSetStructFieldByName(y, "Raster", i,
                                Char("Raster", i < 3 ? "HostService" : "Mech_4kHz"));
  }
  std::size_t one[2] = {1, 1};
  const char* info_fields[] = {"Revision"};
  matvar_t* info = Mat_VarCreateStruct("Info", 2, one, info_fields, 1);
  Mat_VarSetStructFieldByName(info, "Revision", 0, Char("Revision", "1"));
  const char* top_fields[] = {"Info", "X", "Y", "Description"};
  matvar_t* top = Mat_VarCreateStruct(stem.c_str(), 2, one, top_fields, 4);
  Mat_VarSetStructFieldByName(top, "Info", 0, info);
  Mat_VarSetStructFieldByName(top, "X", 0, Row("X", {0.0, 1.0}));
  Mat_VarSetStructFieldByName(top, "Y", 0, y);
  Mat_VarSetStructFieldByName(top, "Description", 0, Char("Description", "seed"));
  const int rc = Mat_VarWrite(mat, top, compression);
  Mat_VarFree(top);
  Mat_Close(mat);
  if (rc != 0) throw bt::IoError("cannot write " + path.string());
}

void TextSeeds(const fs::path& out) {
  const fs::path tmp = out / ".work";
  fs::create_directories(tmp);
  // XJTU: header + 2 columns.
  Recording x = MakeRecording({"horizontal", "vertical"}, 48, 25600);
  bt::ingest::WriteRecording(tmp / "1.csv", x, Format::kXjtu);
  const std::string xjtu = Slurp(tmp / "1.csv");
  Put(out / "fuzz_xjtu_csv/lf.csv", xjtu);
  Put(out / "fuzz_xjtu_csv/crlf.csv", ToCrlf(xjtu));
  Put(out / "fuzz_xjtu_csv/bom.csv", "\xEF\xBB\xBF" + xjtu);
  Put(out / "fuzz_xjtu_csv/one_row.csv",
      "Horizontal_vibration_signals,Vertical_vibration_signals\n-0.1,+2e-3\n");
  // FEMTO: 6 columns with clock, ',' or ';'.
  Recording f = MakeRecording({"horizontal", "vertical"}, 32, 25600);
  f.time_s = 9 * 3600 + 39 * 60 + 39.5;
  bt::ingest::WriteRecording(tmp / "acc_00001.csv", f, Format::kFemto);
  const std::string femto = Slurp(tmp / "acc_00001.csv");
  Put(out / "fuzz_femto_csv/comma.csv", femto);
  Put(out / "fuzz_femto_csv/semicolon.csv", Replace(femto, ',', ';'));
  Put(out / "fuzz_femto_csv/crlf_bom.csv", "\xEF\xBB\xBF" + ToCrlf(femto));
  // IMS: 4 and 8 tab-separated channels.
  bt::ingest::WriteRecording(tmp / "ims4", MakeRecording({"ch1", "ch2", "ch3", "ch4"}, 24, 20000),
                             Format::kIms);
  bt::ingest::WriteRecording(
      tmp / "ims8",
      MakeRecording({"ch1", "ch2", "ch3", "ch4", "ch5", "ch6", "ch7", "ch8"}, 12, 20000),
      Format::kIms);
  Put(out / "fuzz_ims_csv/four", Slurp(tmp / "ims4"));
  Put(out / "fuzz_ims_csv/eight", Slurp(tmp / "ims8"));
  Put(out / "fuzz_ims_csv/blanks", Replace(Slurp(tmp / "ims4"), '\t', ' '));
  fs::remove_all(tmp);
}

void MatSeeds(const fs::path& out) {
  // CWRU, written by bearingtwin's writer; the stem's number gives X<nnn>.
  Recording all = MakeRecording({"DE", "FE", "BA"}, 40, 12000);
  bt::ingest::WriteRecording(out / "fuzz_cwru_mat/105.mat", all, Format::kCwru);
  bt::ingest::WriteRecording(out / "fuzz_cwru_mat/de_only_105.mat",
                             MakeRecording({"DE"}, 24, 12000), Format::kCwru);
  // A set not named after the file (the 174.mat quirk).
  bt::ingest::WriteRecording(out / "fuzz_cwru_mat/x173.mat", MakeRecording({"DE", "FE"}, 16, 48000),
                             Format::kCwru);
  fs::rename(out / "fuzz_cwru_mat/x173.mat", out / "fuzz_cwru_mat/173_quirk");
  WritePaderborn(out / "fuzz_paderborn_mat/N15_M07_F10_KA01_1.mat", true, MAT_COMPRESSION_NONE);
  fs::rename(out / "fuzz_paderborn_mat/N15_M07_F10_KA01_1.mat", out / "fuzz_paderborn_mat/full");
  WritePaderborn(out / "fuzz_paderborn_mat/N15_M07_F10_KA01_1.mat", false, MAT_COMPRESSION_NONE);
  fs::rename(out / "fuzz_paderborn_mat/N15_M07_F10_KA01_1.mat",
             out / "fuzz_paderborn_mat/no_speed");
  WritePaderborn(out / "fuzz_paderborn_mat/N15_M07_F10_KA01_1.mat", true, MAT_COMPRESSION_ZLIB);
  fs::rename(out / "fuzz_paderborn_mat/N15_M07_F10_KA01_1.mat", out / "fuzz_paderborn_mat/zlib");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bt_fuzz_ingest_seeds OUT_DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  try {
    fs::create_directories(out);
    TextSeeds(out);
    MatSeeds(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bt_fuzz_ingest_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
