#include "output.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <unistd.h>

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

void write_text_file_atomically(const std::string& path, const std::string& text) {
  // The same directory keeps the rename on one file system, hence atomic; the process id keeps
  // two concurrent writers of one path from sharing a temporary file.
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw std::runtime_error("cannot write '" + temporary + "'");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot replace '" + path + "'");
  }
}

int32_t strategy_from(const std::string& name) {
  if (name == "pool_only") return MOFB_CANDIDATES_POOL_ONLY;
  if (name == "pool_plus_gaussian") return MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN;
  if (name == "pool_plus_embedding") return MOFB_CANDIDATES_POOL_PLUS_EMBEDDING;
  if (name == "embedding_only") return MOFB_CANDIDATES_EMBEDDING_ONLY;
  if (name == "adaptive") return MOFB_CANDIDATES_ADAPTIVE;
  throw std::runtime_error(
      "--strategy must be pool_only, pool_plus_gaussian, pool_plus_embedding, "
      "embedding_only or adaptive, not '" +
      name + "'");
}

}  // namespace mofb_cli
