#include "ingest/internal/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>

#include "common/error.h"

namespace bt::ingest::internal {
namespace {

struct FdCloser {
  void operator()(int* fd) const {
    if (fd && *fd >= 0) ::close(*fd);
    delete fd;
  }
};

std::string Quote(const std::filesystem::path& file) { return "'" + file.string() + "'"; }

void CheckEncoding(const std::filesystem::path& file, std::string_view bytes) {
  auto starts = [&](std::string_view prefix) { return bytes.substr(0, prefix.size()) == prefix; };
  if (starts(std::string_view("\xFF\xFE\x00\x00", 4)) ||
      starts(std::string_view("\x00\x00\xFE\xFF", 4)))
    throw DataError(Quote(file) + " is UTF-32 encoded; convert it to UTF-8 or ASCII");
  if (starts("\xFF\xFE") || starts("\xFE\xFF"))
    throw DataError(Quote(file) +
                    " is UTF-16 encoded (byte-order mark); convert it to UTF-8 or "
                    "ASCII, e.g. iconv -f UTF-16 -t UTF-8");
  // A NUL byte never occurs in text; in the first bytes it means UTF-16 without BOM or binary.
  const std::size_t probe = std::min<std::size_t>(bytes.size(), 4096);
  const void* nul = std::memchr(bytes.data(), '\0', probe);
  if (nul != nullptr) {
    const auto offset = static_cast<const char*>(nul) - bytes.data();
    throw DataError(Quote(file) + " holds a NUL byte at offset " + std::to_string(offset) +
                    ": it is binary or UTF-16 without byte-order mark, not a text table");
  }
}

}  // namespace

std::string_view StripBom(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

std::string ReadTextFile(const std::filesystem::path& file, std::size_t max_bytes) {
  std::unique_ptr<int, FdCloser> fd(new int(::open(file.c_str(), O_RDONLY | O_CLOEXEC)));
  if (*fd < 0) throw DataError("cannot open " + Quote(file) + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(*fd, &st) != 0)
    throw DataError("cannot stat " + Quote(file) + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw DataError(Quote(file) + " is a folder, not a file");
  if (st.st_size == 0) throw DataError(Quote(file) + " is empty (0 bytes)");
  if (static_cast<std::size_t>(st.st_size) > max_bytes)
    throw DataError(Quote(file) + " has " + std::to_string(st.st_size) + " bytes, more than the " +
                    std::to_string(max_bytes) + " allowed (ReadOptions::max_rows)");
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(*fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw DataError("cannot read " + Quote(file) + ": " + std::strerror(errno));
    if (n == 0) break;  // The file shrank while we read it.
    done += static_cast<std::size_t>(n);
  }
  bytes.resize(done);
  if (bytes.empty()) throw DataError(Quote(file) + " is empty (0 bytes)");
  CheckEncoding(file, bytes);
  return bytes;
}

std::string ReadFirstLine(const std::filesystem::path& file) {
  std::unique_ptr<int, FdCloser> fd(new int(::open(file.c_str(), O_RDONLY | O_CLOEXEC)));
  if (*fd < 0) throw DataError("cannot open " + Quote(file) + ": " + std::strerror(errno));
  std::string bytes;
  char chunk[4096];
  while (bytes.find('\n') == std::string::npos && bytes.size() < (1u << 20)) {
    const ssize_t n = ::read(*fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw DataError("cannot read " + Quote(file) + ": " + std::strerror(errno));
    if (n == 0) break;
    bytes.append(chunk, static_cast<std::size_t>(n));
  }
  if (bytes.empty()) throw DataError(Quote(file) + " is empty (0 bytes)");
  CheckEncoding(file, bytes);
  std::string_view text = StripBom(bytes);
  text = text.substr(0, text.find('\n'));
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  return std::string(text);
}

}  // namespace bt::ingest::internal
