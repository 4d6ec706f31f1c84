#include "util/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "util/error.h"

namespace synergy {

namespace {
std::string errno_text(int e) { return std::strerror(e); }

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int release() {
    int f = fd_;
    fd_ = -1;
    return f;
  }

 private:
  int fd_;
};
}  // namespace

std::string file_name_of(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

std::string read_text_file(const std::string& path, std::uint64_t max_bytes) {
  // O_NONBLOCK: opening a named pipe (or a device) must not wait for a writer; such files are
  // refused below. Reads of a regular file ignore the flag.
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) throw FileError(path, 0, "cannot open: " + errno_text(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw FileError(path, 0, "cannot stat: " + errno_text(errno));
  if (S_ISDIR(st.st_mode)) throw FileError(path, 0, "is a directory, not a file");
  if (!S_ISREG(st.st_mode)) throw FileError(path, 0, "is not a regular file");
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    throw FileError(path, 0,
                    "file is " + std::to_string(st.st_size) + " bytes, larger than the limit of " +
                        std::to_string(max_bytes));
  std::string data(static_cast<size_t>(st.st_size), '\0');
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::read(fd.get(), data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(path, 0, "read failed: " + errno_text(errno));
    }
    if (n == 0) break;  // file shrank while reading
    done += static_cast<size_t>(n);
  }
  data.resize(done);
  return data;
}

void write_file_atomic(const std::string& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  Fd fd(::mkstemp(tmpl.data()));
  if (fd.get() < 0)
    throw std::runtime_error(path + ": cannot create a temporary file: " + errno_text(errno));
  auto fail = [&](const std::string& what, int e) {
    ::unlink(tmpl.c_str());
    throw std::runtime_error(path + ": " + what + ": " + errno_text(e));
  };
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd.get(), content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed", errno);
    }
    done += static_cast<size_t>(n);
  }
  if (::fchmod(fd.get(), 0644) != 0) fail("cannot set permissions", errno);
  if (::fsync(fd.get()) != 0) fail("flush to disk failed", errno);
  if (::close(fd.release()) != 0) fail("close failed", errno);
  if (::rename(tmpl.c_str(), path.c_str()) != 0) fail("cannot replace the file", errno);
  // Make the rename itself durable.
  Fd dfd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dfd.get() >= 0) ::fsync(dfd.get());
}

}  // namespace synergy
