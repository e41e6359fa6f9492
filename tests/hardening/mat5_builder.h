// A byte-level MATLAB v5 writer for fixtures that matio refuses to write: headers declaring
// absurd dimensions, a v7.3 (HDF5) signature. Little-endian, uncompressed (MAT-File Format,
// MathWorks, "Data Element Format").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bt::hardening {

inline void PutLe32(std::string* s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

/// One data element: tag (type, byte count) + payload, padded to 8 bytes.
inline std::string Mat5Element(std::uint32_t type, const std::string& payload) {
  std::string s;
  PutLe32(&s, type);
  PutLe32(&s, static_cast<std::uint32_t>(payload.size()));
  s += payload;
  while (s.size() % 8 != 0) s.push_back('\0');
  return s;
}

inline std::string Mat5Int32s(const std::vector<std::int32_t>& v) {
  std::string s;
  for (auto x : v) PutLe32(&s, static_cast<std::uint32_t>(x));
  return s;
}

/// The 128-byte header: text, 8-byte subsystem offset, version, endian indicator "IM".
inline std::string Mat5Header(
    const std::string& text = "MATLAB 5.0 MAT-file, written by a bearingtwin test",
    std::uint16_t version = 0x0100) {
  std::string h = text.substr(0, 116);
  h.resize(116, ' ');
  h.append(8, '\0');
  h.push_back(static_cast<char>(version & 0xFF));
  h.push_back(static_cast<char>(version >> 8));
  h += "IM";
  return h;
}

constexpr std::uint32_t kMat5Int8 = 1, kMat5Int32 = 5, kMat5Uint32 = 6, kMat5Double = 9,
                        kMat5Matrix = 14;
constexpr std::uint8_t kMxStruct = 2, kMxDouble = 6;

/// A miMATRIX element: array flags (class), dimensions, name, then `body` (data or fields).
inline std::string Mat5Matrix(std::uint8_t mx_class, const std::vector<std::int32_t>& dims,
                              const std::string& name, const std::string& body) {
  std::string flags;
  PutLe32(&flags, mx_class);
  PutLe32(&flags, 0);
  const std::string content = Mat5Element(kMat5Uint32, flags) +
                              Mat5Element(kMat5Int32, Mat5Int32s(dims)) +
                              Mat5Element(kMat5Int8, name) + body;
  return Mat5Element(kMat5Matrix, content);
}

/// A double array whose header declares `dims` but that holds only `values`.
inline std::string Mat5Double(const std::string& name, const std::vector<std::int32_t>& dims,
                              const std::vector<double>& values) {
  std::string data(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
  return Mat5Matrix(kMxDouble, dims, name, Mat5Element(kMat5Double, data));
}

/// A struct array with the given field names (each at most 31 characters) and elements
/// (nelems x nfields miMATRIX elements, field-major within each element).
inline std::string Mat5Struct(const std::string& name, const std::vector<std::int32_t>& dims,
                              const std::vector<std::string>& fields,
                              const std::vector<std::string>& elements) {
  constexpr std::int32_t kLen = 32;
  std::string names;
  for (const auto& f : fields) {
    std::string padded = f;
    padded.resize(kLen, '\0');
    names += padded;
  }
  // The field-name length is a small data element: type and size in one word, 4 bytes of data.
  std::string body;
  PutLe32(&body, (4u << 16) | kMat5Int32);
  PutLe32(&body, static_cast<std::uint32_t>(kLen));
  body += Mat5Element(kMat5Int8, names);
  for (const auto& e : elements) body += e;
  return Mat5Matrix(kMxStruct, dims, name, body);
}

/// A MATLAB 7.3 file as MATLAB writes it: a 128-byte text header (version 0x0200), then the
/// HDF5 superblock signature at offset 512.
inline std::string Mat73File() {
  std::string f = Mat5Header(
      "MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2024 "
      "HDF5 schema 1.00 .",
      0x0200);
  f.resize(512, '\0');
  f += std::string("\x89HDF\r\n\x1a\n", 8);
  f.append(88, '\0');
  return f;
}

}  // namespace bt::hardening
