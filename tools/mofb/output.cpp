#include "output.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace mofb_cli {

void check(mofb_status status) {
  if (status != MOFB_OK) throw ApiError(status, mofb_last_error());
}

Env::Env(const std::string& id) { check(mofb_env_create(&env_, id.c_str(), nullptr)); }

mofb_env_spec Env::spec() const {
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  check(mofb_env_get_spec(&spec, env_));
  return spec;
}

std::vector<std::string> Env::objective_names() const {
  const mofb_env_spec s = spec();
  std::vector<std::string> names;
  for (uint32_t i = 0; i < s.reward_dim; ++i) names.emplace_back(s.objective_names[i]);
  return names;
}

std::vector<std::string> builtin_ids() {
  std::vector<std::string> ids;
  for (size_t i = 0; i < mofb_env_builtin_count(); ++i) {
    const char* id = nullptr;
    check(mofb_env_builtin_id(&id, i));
    ids.emplace_back(id);
  }
  return ids;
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

}  // namespace mofb_cli
