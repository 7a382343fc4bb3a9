#include "core/io/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <utility>

#include "core/util/error.h"

namespace mofb::core::io {
namespace {

// Callers pass errno saved right after the failing call: building the message allocates, and
// an allocation may change errno.
[[noreturn]] void throw_io(const std::string& path, const std::string& what, int error_number) {
  throw Error(ErrorKind::io, path + ": " + what + ": " + std::strerror(error_number));
}

// Closes a file descriptor on scope exit (errors from close are irrelevant on these paths:
// the file is either read-only or about to be deleted).
class ScopedDescriptor {
 public:
  explicit ScopedDescriptor(int fd) : fd_(fd) {}
  ScopedDescriptor(const ScopedDescriptor&) = delete;
  ScopedDescriptor& operator=(const ScopedDescriptor&) = delete;
  ~ScopedDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // Gives up ownership, for a caller that closes the descriptor itself and checks the result.
  int release() {
    int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_;
};

// A temporary file that is deleted on scope exit unless it was renamed into place.
struct TemporaryFile {
  std::string path;
  ScopedDescriptor fd{-1};
  bool renamed = false;

  TemporaryFile(std::string temporary_path, int descriptor)
      : path(std::move(temporary_path)), fd(descriptor) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (!renamed) ::unlink(path.c_str());
  }
};

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

void check_target_path(const std::string& path) {
  require(!path.empty(), ErrorKind::invalid_argument, "write_file_atomically: the path is empty");
  require(path.back() != '/', ErrorKind::invalid_argument,
          "write_file_atomically: " + path + ": the path names a directory, not a file");
}

// A name no other writer uses: the process id separates processes, the counter threads and
// successive calls. O_EXCL makes a clash (a leftover of a crashed process that had the same
// id) fail instead of writing into someone else's file, and we then try the next name.
std::string next_temporary_path(const std::string& path) {
  static std::atomic<std::uint64_t> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

// Removes the temporary files of writers of `path` that died before renaming them (killed or
// crashed: nothing else could clean up), so that crashes do not pile up files next to it. A
// temporary is "<path>.tmp.<pid>.<n>"; it is stale when no process <pid> exists. (This assumes
// the writers run on this host; on a directory shared over the network a remote writer's
// temporary could be taken for stale, and that writer's save would then fail, not corrupt.)
// Best effort: any failure here is ignored, the save itself reports its own errors.
void remove_stale_temporaries(const std::string& path) {
  const std::string directory = directory_of(path);
  const std::size_t slash = path.find_last_of('/');
  const std::string prefix = (slash == std::string::npos ? path : path.substr(slash + 1)) + ".tmp.";
  std::unique_ptr<DIR, int (*)(DIR*)> dir(::opendir(directory.c_str()), ::closedir);
  if (!dir) return;
  while (const dirent* entry = ::readdir(dir.get())) {
    const std::string name = entry->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid <= 0 || end == nullptr || *end != '.' || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or unknown
    ::unlink((directory + "/" + name).c_str());
  }
}

std::unique_ptr<TemporaryFile> create_temporary_file(const std::string& path) {
  constexpr int kMaxAttempts = 100;
  int error_number = EEXIST;
  for (int attempt = 0; attempt < kMaxAttempts && error_number == EEXIST; ++attempt) {
    std::string temporary_path = next_temporary_path(path);
    const int fd = ::open(temporary_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) return std::make_unique<TemporaryFile>(std::move(temporary_path), fd);
    error_number = errno;
    if (error_number == EINTR) error_number = EEXIST;  // interrupted: simply try again
  }
  throw_io(path, "cannot create a temporary file in directory " + directory_of(path), error_number);
}

// Makes the rename itself durable: without this a crash right after a successful return
// could bring back the old directory entry.
void sync_directory_of(const std::string& path) {
  ScopedDescriptor directory(
      ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (directory.get() < 0) {
    const int error_number = errno;
    throw_io(path, "the new file is in place, but opening its directory to sync it failed",
             error_number);
  }
  if (::fsync(directory.get()) != 0) {
    const int error_number = errno;
    // Some file systems cannot sync a directory and say EINVAL; nothing more can be done there.
    if (error_number == EINVAL) return;
    throw_io(path, "the new file is in place, but syncing its directory failed", error_number);
  }
}

[[noreturn]] void throw_too_large(const std::string& path, const std::string& how_large,
                                  std::size_t max_bytes) {
  throw Error(ErrorKind::io, path + ": the file " + how_large + " than the limit of " +
                                 std::to_string(max_bytes) + " bytes");
}

}  // namespace

void AtomicFileSink::write(const void* data, std::size_t size) {
  const char* next = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd_, next, size);
    if (written < 0) {
      const int error_number = errno;
      if (error_number == EINTR) continue;
      throw_io(
          target_,
          "writing the temporary file failed after " + std::to_string(bytes_written_) + " bytes",
          error_number);
    }
    // A regular file never accepts zero bytes of a non-empty write without an error; treat
    // it as one rather than loop forever.
    if (written == 0) throw_io(target_, "writing the temporary file made no progress", EIO);
    next += written;
    size -= static_cast<std::size_t>(written);
    bytes_written_ += static_cast<std::uint64_t>(written);
  }
}

void write_file_atomically(const std::string& path,
                           const std::function<void(AtomicFileSink&)>& writer) {
  check_target_path(path);
  remove_stale_temporaries(path);
  std::unique_ptr<TemporaryFile> temporary = create_temporary_file(path);
  AtomicFileSink sink(temporary->fd.get(), path);
  writer(sink);
  // The data must be on disk before the rename makes it visible, or a crash could leave an
  // empty or partial file under the final name.
  if (::fsync(temporary->fd.get()) != 0) {
    const int error_number = errno;
    throw_io(path, "flushing the temporary file to disk failed", error_number);
  }
  // close can report a deferred write error (e.g. on NFS). On Linux EINTR still closes the
  // descriptor, and the data is already synced, so it is not a failure.
  if (::close(temporary->fd.release()) != 0 && errno != EINTR) {
    const int error_number = errno;
    throw_io(path, "closing the temporary file failed", error_number);
  }
  if (::rename(temporary->path.c_str(), path.c_str()) != 0) {
    const int error_number = errno;
    throw_io(path, "renaming the temporary file " + temporary->path + " over it failed",
             error_number);
  }
  temporary->renamed = true;
  sync_directory_of(path);
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  write_file_atomically(path, [&bytes](AtomicFileSink& sink) { sink.write(bytes); });
}

std::string read_file(const std::string& path, std::size_t max_bytes) {
  require(!path.empty(), ErrorKind::invalid_argument, "read_file: the path is empty");
  ScopedDescriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (file.get() < 0) {
    const int error_number = errno;
    throw_io(path, "cannot open the file for reading", error_number);
  }
  struct stat info {};
  if (::fstat(file.get(), &info) != 0) {
    const int error_number = errno;
    throw_io(path, "cannot query the file", error_number);
  }
  if (S_ISDIR(info.st_mode)) throw Error(ErrorKind::io, path + ": is a directory, not a file");

  std::string contents;
  if (S_ISREG(info.st_mode)) {
    // Refuse early, before allocating; the loop below still guards against a growing file.
    const auto size = static_cast<std::uint64_t>(info.st_size);
    if (size > max_bytes) {
      throw_too_large(path, "is " + std::to_string(size) + " bytes, more", max_bytes);
    }
    contents.reserve(static_cast<std::size_t>(size));
  }
  char buffer[1 << 16];
  for (;;) {
    const ssize_t count = ::read(file.get(), buffer, sizeof buffer);
    if (count < 0) {
      const int error_number = errno;
      if (error_number == EINTR) continue;
      throw_io(path, "reading the file failed after " + std::to_string(contents.size()) + " bytes",
               error_number);
    }
    if (count == 0) break;
    if (static_cast<std::size_t>(count) > max_bytes - contents.size()) {
      throw_too_large(path, "holds more", max_bytes);
    }
    contents.append(buffer, static_cast<std::size_t>(count));
  }
  return contents;
}

}  // namespace mofb::core::io
