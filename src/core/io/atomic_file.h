// Whole-file writes that either fully replace the target or leave it untouched, and bounded
// whole-file reads. Checkpoints are written through these so that a crash, a full disk or a
// failing writer never leaves a half-written file where a good one used to be.
//
// Failures throw mofb::core::Error with ErrorKind::io and a message of the form
// "<path>: <what failed>: <strerror>".
//
// File-size limits: when the process runs under RLIMIT_FSIZE, the kernel sends SIGXFSZ to a
// write that crosses the limit, and the default action of that signal ends the process. The
// library never installs signal handlers, so callers who set RLIMIT_FSIZE get a clean
// Error(io, "... File too large") only if they ignore SIGXFSZ (signal(SIGXFSZ, SIG_IGN)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

namespace mofb::core::io {

// The writer's handle on the temporary file of write_file_atomically. Every write is checked:
// a short or failed write throws Error(io) naming the target path, so a writer never needs
// to check anything itself. Writes go straight to the file descriptor (no user-space
// buffer), so the error is reported by the write that caused it.
class AtomicFileSink {
 public:
  // Constructed by write_file_atomically only. `target` is the final path, for messages.
  AtomicFileSink(int fd, std::string target) : fd_(fd), target_(std::move(target)) {}

  void write(const void* data, std::size_t size);
  void write(const std::string& bytes) { write(bytes.data(), bytes.size()); }
  std::uint64_t bytes_written() const { return bytes_written_; }

 private:
  int fd_;
  std::string target_;
  std::uint64_t bytes_written_ = 0;
};

// Writes a new file at `path` by calling `writer` on a temporary file created (O_EXCL, mode
// 0644 masked by the umask) in the same directory, then flushing it to disk (fsync),
// renaming it over `path` and syncing the directory. After a successful return the new
// contents are durable; a crash at any point leaves either the old or the new file.
//
// On any failure before the rename (the writer throws, a write fails with ENOSPC or EFBIG,
// fsync or close fails, the directory does not exist, `path` is a directory) the temporary
// file is removed, the previous file at `path`, if any, is left untouched, and the exception
// propagates: Error(io) for file-system failures, or whatever the writer threw. If only the
// final directory sync fails, the new file is already in place and Error(io) says so.
//
// Notes: `path` replaces a symbolic link rather than the file it points to; the new file
// does not inherit the permissions of the one it replaces. An empty path is
// Error(invalid_argument). Safe to call from several threads, also for the same path (the
// last rename wins and each temporary file has a unique name).
void write_file_atomically(const std::string& path,
                           const std::function<void(AtomicFileSink&)>& writer);

// The same, for contents already in memory.
void write_file_atomically(const std::string& path, const std::string& bytes);

// The whole contents of the file at `path`. Throws Error(io) when it does not exist, cannot
// be read, is a directory, or holds more than `max_bytes` bytes (a guard against loading an
// absurdly large or wrong file into memory).
std::string read_file(const std::string& path, std::size_t max_bytes);

}  // namespace mofb::core::io
