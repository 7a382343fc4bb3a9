#include "output.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace mofb_cli {

namespace {

std::pair<std::string, double> parse_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw std::runtime_error("--set expects name=value, got '" + assignment + "'");
  const std::string name = assignment.substr(0, eq);
  try {
    return {name, std::stod(assignment.substr(eq + 1))};
  } catch (const std::exception&) {
    throw std::runtime_error("--set " + name + ": '" + assignment.substr(eq + 1) +
                             "' is not a number");
  }
}

}  // namespace

void set_agent_params(Agent& agent, const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) {
    const auto [name, value] = parse_assignment(assignment);
    agent.set_param(name, value);
  }
}

bool agent_params_match(const Agent& agent, const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) {
    const auto [name, value] = parse_assignment(assignment);
    if (agent.param(name) != value) return false;
  }
  return true;
}

std::string format_number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

void print_table(const std::vector<std::string>& header,
                 const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
      width[c] = std::max(width[c], row[c].size());
    }
  }
  auto print_row = [&](const std::vector<std::string>& row) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      std::string cell = row[c];
      if (c + 1 < row.size()) cell.resize(width[c] + 2, ' ');
      line += cell;
    }
    std::cout << line << '\n';
  };
  print_row(header);
  for (const auto& row : rows) print_row(row);
}

namespace {
bool stderr_is_terminal() {
  static const bool terminal = ::isatty(STDERR_FILENO) == 1;
  return terminal;
}
}  // namespace

void progress_line(const char* text, bool milestone) {
  if (stderr_is_terminal()) {
    std::fprintf(stderr, "\r%s", text);
  } else if (milestone) {
    std::fprintf(stderr, "%s\n", text);
  }
  std::fflush(stderr);
}

void end_progress() {
  if (stderr_is_terminal()) std::fprintf(stderr, "\n");
}

// Durable as the library's checkpoints are (src/core/io/atomic_file.cpp, which the CLI cannot
// call: it uses the public API only): the data are synced before the rename makes them
// visible, and the directory after it, so a crash leaves the old file or the whole new one.
void write_text_file_atomically(const std::string& path, const std::string& text) {
  // The same directory keeps the rename on one file system, hence atomic; the process id keeps
  // two concurrent writers of one path from sharing a temporary file.
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + what + " (" + reason + ")");
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("creating " + temporary + " failed");
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail("writing " + temporary + " failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("syncing " + temporary + " failed");
  }
  if (::close(fd) != 0 && errno != EINTR) fail("closing " + temporary + " failed");
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail("renaming " + temporary + " failed");
  // The rename itself reaches the disk with the directory (some file systems refuse to sync a
  // directory, EINVAL: nothing more can be done there).
  const std::size_t slash = path.find_last_of('/');
  const std::string directory = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    const bool synced = ::fsync(dir_fd) == 0 || errno == EINVAL;
    ::close(dir_fd);
    if (!synced) throw std::runtime_error("cannot sync the directory of '" + path + "'");
  }
}

int32_t enum_option(mofb_enum_kind kind, const std::string& name, const char* option) {
  int32_t value = 0;
  if (mofb_enum_value(&value, kind, name.c_str()) == MOFB_OK) return value;
  // The library's names use underscores; a command line may spell them with hyphens
  // ("whole-pool", as 1.1's --protocol did).
  std::string underscored = name;
  std::replace(underscored.begin(), underscored.end(), '-', '_');
  if (mofb_enum_value(&value, kind, underscored.c_str()) == MOFB_OK) return value;
  throw std::runtime_error(std::string(option) + " must be one of " + joined_names(kind) +
                           ", not '" + name + "'");
}

std::string joined_names(mofb_enum_kind kind) {
  std::string out;
  for (const std::string& name : mofb::enum_names(kind)) out += (out.empty() ? "" : ", ") + name;
  return out;
}

int32_t strategy_from(const std::string& name) {
  return enum_option(MOFB_ENUM_CANDIDATE_STRATEGY, name, "--strategy");
}

}  // namespace mofb_cli
