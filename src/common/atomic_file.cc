#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace bt {
namespace {

void FsyncPath(const std::filesystem::path& p) {
  int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::filesystem::path TempPathFor(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  std::ostringstream name;
  name << "." << path.filename().string() << ".tmp." << ::getpid() << "." << counter++;
  return path.parent_path() / name.str();
}

void CommitTempFile(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  FsyncPath(tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError("cannot rename temporary file to '" + path.string() + "': " + ec.message());
  }
  FsyncPath(path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
}

void WriteFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& writer) {
  std::error_code ec;
  if (!path.parent_path().empty()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec)
      throw IoError("cannot create folder '" + path.parent_path().string() + "': " + ec.message());
  }
  const std::filesystem::path tmp = TempPathFor(path);
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw IoError("cannot open '" + tmp.string() + "' for writing: " + std::strerror(errno));
    writer(out);
    out.flush();
    if (!out) throw IoError("write to '" + path.string() + "' failed");
    out.close();
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  CommitTempFile(tmp, path);
}

void WriteFileAtomic(const std::filesystem::path& path, std::string_view content) {
  WriteFileAtomic(path, [&](std::ostream& out) { out.write(content.data(), content.size()); });
}

}  // namespace bt
