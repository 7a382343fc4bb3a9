#include "core/io/atomic_file.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "core_errors.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/util/error.h"

namespace mofb::core::io {
namespace {

// A fresh directory per test, removed afterwards.
class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (std::filesystem::temp_directory_path() / "mofb-io-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    directory_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  std::string path(const std::string& name) const { return directory_ + "/" + name; }

  // The names in the directory, sorted: shows any leftover temporary file.
  std::vector<std::string> directory_listing() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(directory_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  std::string directory_;
};

// Read independently of read_file, so the writer is not checked against itself.
std::string contents_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void put_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Runs `call`, expects Error(kind) and returns its message.

const std::string kBinary("head\0\x01\xff\n\r tail", 14);

TEST_F(AtomicFileTest, WritesTheGivenBytesAndLeavesNoTemporaryFile) {
  write_file_atomically(path("out.bin"), kBinary);
  EXPECT_EQ(contents_of(path("out.bin")), kBinary);
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"out.bin"});
}

TEST_F(AtomicFileTest, WritesAnEmptyFile) {
  write_file_atomically(path("empty"), std::string());
  EXPECT_TRUE(std::filesystem::exists(path("empty")));
  EXPECT_EQ(std::filesystem::file_size(path("empty")), 0u);
}

TEST_F(AtomicFileTest, ReplacesAnExistingFile) {
  put_file(path("out"), "old contents that are longer than the new ones");
  write_file_atomically(path("out"), std::string("new"));
  EXPECT_EQ(contents_of(path("out")), "new");
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"out"});
}

TEST_F(AtomicFileTest, StreamingWriterKeepsEveryWriteInOrder) {
  write_file_atomically(path("out"), [](AtomicFileSink& sink) {
    for (int i = 0; i < 1000; ++i) sink.write(std::to_string(i) + ",");
    EXPECT_EQ(sink.bytes_written(), 3890u);
  });
  std::string expected;
  for (int i = 0; i < 1000; ++i) expected += std::to_string(i) + ",";
  EXPECT_EQ(contents_of(path("out")), expected);
}

TEST_F(AtomicFileTest, WorksWithAPathRelativeToTheCurrentDirectory) {
  const auto previous = std::filesystem::current_path();
  std::filesystem::current_path(directory_);
  write_file_atomically("relative", std::string("x"));
  std::filesystem::current_path(previous);
  EXPECT_EQ(contents_of(path("relative")), "x");
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"relative"});
}

TEST_F(AtomicFileTest, NewFileModeIs0644MaskedByTheUmask) {
  const mode_t previous = ::umask(022);
  write_file_atomically(path("public"), std::string("x"));
  ::umask(077);
  write_file_atomically(path("private"), std::string("x"));
  ::umask(previous);
  struct stat info {};
  ASSERT_EQ(::stat(path("public").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);
  ASSERT_EQ(::stat(path("private").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
}

TEST_F(AtomicFileTest, WriterThatThrowsMidwayLeavesTheOldFileUntouched) {
  put_file(path("out"), "old");
  EXPECT_THROW(write_file_atomically(path("out"),
                                     [](AtomicFileSink& sink) {
                                       sink.write(std::string(100000, 'n'));
                                       throw std::runtime_error("the writer gave up");
                                     }),
               std::runtime_error);
  EXPECT_EQ(contents_of(path("out")), "old");
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"out"});
}

TEST_F(AtomicFileTest, WriterErrorPropagatesWithItsKind) {
  const std::string message = error_message(ErrorKind::callback, [&] {
    write_file_atomically(path("out"), [](AtomicFileSink& sink) {
      sink.write(std::string("partial"));
      throw Error(ErrorKind::callback, "the writer's own message");
    });
  });
  EXPECT_EQ(message, "the writer's own message");
  EXPECT_TRUE(directory_listing().empty());
}

TEST_F(AtomicFileTest, MissingDirectoryGivesAClearError) {
  const std::string target = path("missing/out");
  const std::string message =
      error_message(ErrorKind::io, [&] { write_file_atomically(target, std::string("x")); });
  EXPECT_EQ(message.rfind(target + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("temporary file"), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
  EXPECT_TRUE(directory_listing().empty());
}

TEST_F(AtomicFileTest, TargetThatIsADirectoryIsRefusedAndCleanedUp) {
  std::filesystem::create_directory(path("sub"));
  std::filesystem::create_directory(path("sub/inner"));  // a non-empty directory
  const std::string message =
      error_message(ErrorKind::io, [&] { write_file_atomically(path("sub"), std::string("x")); });
  EXPECT_NE(message.find("renaming"), std::string::npos) << message;
  EXPECT_TRUE(std::filesystem::is_directory(path("sub/inner")));
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"sub"});
}

TEST_F(AtomicFileTest, EmptyPathOrDirectoryPathIsAnInvalidArgument) {
  error_message(ErrorKind::invalid_argument, [] { write_file_atomically("", std::string("x")); });
  error_message(ErrorKind::invalid_argument,
                [&] { write_file_atomically(directory_ + "/", std::string("x")); });
  error_message(ErrorKind::invalid_argument, [] { read_file("", 10); });
}

// Exit codes of the child in the file-size-limit test.
enum ChildResult {
  kChildOk = 0,
  kChildWrongError = 2,
  kChildOtherException = 3,
  kChildNoError = 4
};

ChildResult expect_file_too_large(const std::string& target, const std::function<void()>& write) {
  try {
    write();
  } catch (const Error& error) {
    const std::string message = error.what();
    const bool as_expected = error.kind() == ErrorKind::io && message.rfind(target, 0) == 0 &&
                             message.find("File too large") != std::string::npos;
    return as_expected ? kChildOk : kChildWrongError;
  } catch (...) {
    return kChildOtherException;
  }
  return kChildNoError;
}

TEST_F(AtomicFileTest, FileSizeLimitGivesAnIoErrorAndKeepsTheOldFile) {
  const std::string target = path("out");
  put_file(target, "old");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Only the child runs under the limit. Without ignoring SIGXFSZ the write crossing the
    // limit would kill it (see atomic_file.h).
    ::signal(SIGXFSZ, SIG_IGN);
    const struct rlimit limit { 4096, 4096 };
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(5);
    const std::string big(1 << 20, 'b');
    ChildResult result = expect_file_too_large(target, [&] { write_file_atomically(target, big); });
    if (result == kChildOk) {
      // The same through many small writes: one of them crosses the limit.
      result = expect_file_too_large(target, [&] {
        write_file_atomically(target, [](AtomicFileSink& sink) {
          for (int i = 0; i < 1000; ++i) sink.write(std::string(100, 's'));
        });
      });
    }
    ::_exit(result);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child was killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), kChildOk);
  EXPECT_EQ(contents_of(target), "old");
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"out"});
}

TEST_F(AtomicFileTest, ConcurrentWritersToOnePathLeaveOneCompleteFile) {
  const std::string target = path("out");
  constexpr std::size_t kSize = 1 << 16;
  std::vector<std::thread> writers;
  for (char letter = 'a'; letter < 'e'; ++letter) {
    writers.emplace_back([&target, letter] {
      for (int i = 0; i < 20; ++i) write_file_atomically(target, std::string(kSize, letter));
    });
  }
  for (std::thread& writer : writers) writer.join();
  const std::string contents = contents_of(target);
  ASSERT_EQ(contents.size(), kSize);
  EXPECT_EQ(contents, std::string(kSize, contents[0]));
  EXPECT_EQ(directory_listing(), std::vector<std::string>{"out"});
}

TEST_F(AtomicFileTest, ReadFileReturnsTheWholeFile) {
  put_file(path("in"), kBinary);
  EXPECT_EQ(read_file(path("in"), kBinary.size()), kBinary);
  EXPECT_EQ(read_file(path("in"), 1 << 20), kBinary);
  put_file(path("empty"), "");
  EXPECT_EQ(read_file(path("empty"), 0), "");
  const std::string large(300000, 'L');  // several read chunks
  put_file(path("large"), large);
  EXPECT_EQ(read_file(path("large"), large.size()), large);
}

TEST_F(AtomicFileTest, ReadFileOfAMissingFileNamesIt) {
  const std::string message = error_message(ErrorKind::io, [&] { read_file(path("absent"), 10); });
  EXPECT_EQ(message.rfind(path("absent") + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
}

TEST_F(AtomicFileTest, ReadFileRefusesADirectory) {
  const std::string message = error_message(ErrorKind::io, [&] { read_file(directory_, 10); });
  EXPECT_NE(message.find("is a directory"), std::string::npos) << message;
}

TEST_F(AtomicFileTest, ReadFileRefusesAFileAboveTheLimit) {
  put_file(path("in"), "four");
  const std::string message = error_message(ErrorKind::io, [&] { read_file(path("in"), 3); });
  EXPECT_NE(message.find("is 4 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("limit of 3 bytes"), std::string::npos) << message;
}

TEST_F(AtomicFileTest, ReadFileRefusesAnUnreadableFile) {
  put_file(path("secret"), "x");
  ASSERT_EQ(::chmod(path("secret").c_str(), 0), 0);
  // Root reads files whatever their permissions: check in a child that gives up root.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    constexpr uid_t kNobody = 65534;
    if (::geteuid() == 0 && (::setgid(kNobody) != 0 || ::setuid(kNobody) != 0)) ::_exit(5);
    try {
      read_file(path("secret"), 10);
    } catch (const Error& error) {
      const std::string message = error.what();
      const bool as_expected = error.kind() == ErrorKind::io &&
                               message.rfind(path("secret") + ": ", 0) == 0 &&
                               message.find("Permission denied") != std::string::npos;
      ::_exit(as_expected ? 0 : 2);
    }
    ::_exit(4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace mofb::core::io
