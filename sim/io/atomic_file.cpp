#include "sim/io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace bubbles {

namespace {

[[noreturn]] void throw_errno(const std::string& what, const std::string& path, int err) {
  throw WriteError("cannot " + what + " '" + path + "': " + std::strerror(err));
}

// Folder that holds `path` ("." for a bare file name), for the directory fsync.
std::string parent_folder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// Closes a descriptor once; reports close() errors (NFS and some full-disk cases
// only surface there).
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { if (fd_ >= 0) ::close(fd_); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int close_now() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }

 private:
  int fd_;
};

}  // namespace

std::string atomic_temp_path(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

namespace {

// Fault injection for the full-disk test (tests/app/cli_test.cpp): with
// BUBBLES_TEST_DISK_FULL_AFTER_BYTES=N in the environment, every write past the first N
// bytes this process writes through write_all_fd fails with ENOSPC, as on a full disk.
// Read once; unset (the normal case) costs one branch per write.
int64_t disk_full_budget() {
  static const int64_t budget = [] {
    const char* v = std::getenv("BUBBLES_TEST_DISK_FULL_AFTER_BYTES");
    return v ? int64_t(std::strtoll(v, nullptr, 10)) : int64_t(-1);
  }();
  return budget;
}
std::atomic<int64_t> g_bytes_written{0};

}  // namespace

void write_all_fd(int fd, std::string_view bytes, const std::string& label) {
  const char* p = bytes.data();
  size_t left = bytes.size();
  if (const int64_t budget = disk_full_budget(); budget >= 0) {
    if (g_bytes_written.fetch_add(int64_t(left)) + int64_t(left) > budget) throw_errno("write", label, ENOSPC);
  }
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_errno("write", label, errno);
    }
    if (n == 0) throw_errno("write", label, ENOSPC);
    p += n;
    left -= size_t(n);
  }
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = atomic_temp_path(path);
  // Step 1: write and flush the temporary file.
  {
    Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) throw_errno("create", tmp, errno);
    try {
      write_all_fd(fd.get(), bytes, tmp);
      if (::fsync(fd.get()) != 0) throw_errno("flush", tmp, errno);
      if (fd.close_now() != 0) throw_errno("close", tmp, errno);
    } catch (...) {
      ::unlink(tmp.c_str());
      throw;
    }
  }
  // Step 2: replace the target in one step.
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw_errno("rename '" + tmp + "' to", path, err);
  }
  // Step 3: make the rename itself durable (best effort: some filesystems refuse
  // fsync on folders, which does not make the file any less complete).
  const int dir = ::open(parent_folder(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

int remove_stale_temp_files(const std::string& dir) {
  std::error_code ec;
  int removed = 0;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const size_t at = name.rfind(".tmp-");
    if (at == std::string::npos || at + 5 == name.size()) continue;
    if (name.find_first_not_of("0123456789", at + 5) != std::string::npos) continue;
    std::error_code rm;
    if (it->is_regular_file(rm) && std::filesystem::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

void make_directories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw WriteError("cannot create folder '" + path + "': " + ec.message());
  if (!std::filesystem::is_directory(path, ec))
    throw WriteError("cannot create folder '" + path + "': a file of that name exists");
}

}  // namespace bubbles
