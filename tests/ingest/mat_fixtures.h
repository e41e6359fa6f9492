// Writes .mat fixtures with matio's own write API, independent of bearingtwin's writer.
#pragma once

#include <matio.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace bt::ingest::testing {

struct MatCloser {
  void operator()(mat_t* m) const {
    if (m) Mat_Close(m);
  }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;

inline MatPtr CreateMat(const std::filesystem::path& path) {
  std::filesystem::create_directories(path.parent_path());
  return MatPtr(Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5));
}

/// A double array of shape rows × cols (column-major data); the caller frees or hands it on.
inline matvar_t* DoubleVar(const std::string& name, const std::vector<double>& data,
                           std::size_t rows, std::size_t cols) {
  std::size_t dims[2] = {rows, cols};
  return Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                       const_cast<double*>(data.data()), 0);
}

inline matvar_t* CharVar(const std::string& name, const std::string& text) {
  std::size_t dims[2] = {1, text.size()};
  return Mat_VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UINT8, 2, dims,
                       const_cast<char*>(text.data()), 0);
}

inline void WriteVar(mat_t* mat, matvar_t* var) {
  Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
  Mat_VarFree(var);
}

/// Writes a column vector variable `name` = data.
inline void WriteColumn(mat_t* mat, const std::string& name, const std::vector<double>& data) {
  WriteVar(mat, DoubleVar(name, data, data.size(), 1));
}

/// One channel of a Paderborn Y (or X) struct array element.
struct PaderbornChannel {
  std::string name, raster, unit;
  std::vector<double> data;
};

/// Writes `stem` = struct {Info, X, Y, Description} with Y a 1×N struct array
/// {Name, Type, Data, Unit, Raster}, the layout of the Paderborn files [Lessmeier2016] as
/// docs/data.md ("Formats") describes it.
inline void WritePaderborn(const std::filesystem::path& path,
                           const std::vector<PaderbornChannel>& y,
                           const std::string& stem_override = "") {
  auto mat = CreateMat(path);
  const std::string stem = stem_override.empty() ? path.stem().string() : stem_override;
  const char* top_fields[] = {"Info", "X", "Y", "Description"};
  std::size_t one[2] = {1, 1};
  matvar_t* top = Mat_VarCreateStruct(stem.c_str(), 2, one, top_fields, 4);
  const char* ch_fields[] = {"Name", "Type", "Data", "Unit", "Raster"};
  std::size_t ydims[2] = {1, y.size()};
  matvar_t* ys = Mat_VarCreateStruct("Y", 2, ydims, ch_fields, 5);
  for (std::size_t i = 0; i < y.size(); ++i) {
    Mat_VarSetStructFieldByName(ys, "Name", i, CharVar("Name", y[i].name));
    Mat_VarSetStructFieldByName(ys, "Type", i, CharVar("Type", "Data"));
    Mat_VarSetStructFieldByName(ys, "Data", i, DoubleVar("Data", y[i].data, 1, y[i].data.size()));
    Mat_VarSetStructFieldByName(ys, "Unit", i, CharVar("Unit", y[i].unit));
    Mat_VarSetStructFieldByName(ys, "Raster", i, CharVar("Raster", y[i].raster));
  }
  std::size_t xdims[2] = {1, 3};
  matvar_t* xs = Mat_VarCreateStruct("X", 2, xdims, ch_fields, 5);
  const char* rasters[] = {"Mech_4kHz", "HostService", "Temp_1Hz"};
  for (std::size_t i = 0; i < 3; ++i) {
    Mat_VarSetStructFieldByName(xs, "Name", i, CharVar("Name", rasters[i]));
    Mat_VarSetStructFieldByName(xs, "Type", i, CharVar("Type", "Time"));
    Mat_VarSetStructFieldByName(xs, "Data", i, DoubleVar("Data", {0.0, 1.0}, 1, 2));
    Mat_VarSetStructFieldByName(xs, "Unit", i, CharVar("Unit", "s"));
    Mat_VarSetStructFieldByName(xs, "Raster", i, CharVar("Raster", rasters[i]));
  }
  const char* info_fields[] = {"Revision", "MeasurementID"};
  matvar_t* info = Mat_VarCreateStruct("Info", 2, one, info_fields, 2);
  Mat_VarSetStructFieldByName(info, "Revision", 0, CharVar("Revision", "1"));
  Mat_VarSetStructFieldByName(info, "MeasurementID", 0, CharVar("MeasurementID", stem));
  const char* desc_fields[] = {"Measurement"};
  matvar_t* desc = Mat_VarCreateStruct("Description", 2, one, desc_fields, 1);
  Mat_VarSetStructFieldByName(desc, "Measurement", 0, CharVar("Measurement", "time limit 4.0 s"));
  Mat_VarSetStructFieldByName(top, "Info", 0, info);
  Mat_VarSetStructFieldByName(top, "X", 0, xs);
  Mat_VarSetStructFieldByName(top, "Y", 0, ys);
  Mat_VarSetStructFieldByName(top, "Description", 0, desc);
  WriteVar(mat.get(), top);
}

/// The seven Paderborn channels in file order, with short data of the documented raster ratios.
inline std::vector<PaderbornChannel> PaderbornChannels(std::size_t n64k) {
  auto ramp = [](std::size_t n, double a, double b) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i)
      v[i] = a + b * std::sin(0.01 * static_cast<double>(i) * (1 + a));
    return v;
  };
  const std::size_t n4k = n64k / 16;
  return {{"force", "Mech_4kHz", "N", std::vector<double>(n4k, 1000.0)},
          {"phase_current_1", "HostService", "A", ramp(n64k, 0.1, 2.0)},
          {"phase_current_2", "HostService", "A", ramp(n64k, 0.2, 2.0)},
          {"speed", "Mech_4kHz", "rpm", std::vector<double>(n4k, 1497.0)},
          {"temp_2_bearing_module", "Temp_1Hz", "degC", std::vector<double>(5, 45.0)},
          {"torque", "Mech_4kHz", "Nm", std::vector<double>(n4k, 1.2)},
          {"vibration_1", "HostService", "m/s^2", ramp(n64k, 0.3, 5.0)}};
}

}  // namespace bt::ingest::testing
