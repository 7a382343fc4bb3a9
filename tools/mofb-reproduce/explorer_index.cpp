#include "explorer_index.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "output.h"

namespace mofb_reproduce {
namespace {

namespace fs = std::filesystem;

std::string escaped(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    if (ch == '&')
      out += "&amp;";
    else if (ch == '<')
      out += "&lt;";
    else if (ch == '>')
      out += "&gt;";
    else if (ch == '"')
      out += "&quot;";
    else
      out += ch;
  }
  return out;
}

// The cells a page's row shows, from the results JSON beside it (dashes without one).
std::string summary_cells(const fs::path& json_path) {
  std::ifstream in(json_path);
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.contains("metrics")) return "<td>–</td><td>–</td><td>–</td>";
  const nlohmann::json& m = doc["metrics"]["selected"];
  std::ostringstream row;
  row << "<td>" << escaped(doc.value("environment", "")) << "</td><td>";
  if (m["hypervolume"].is_number()) row << m["hypervolume"].get<double>();
  row << "</td><td>";
  if (m.value("has_reference", false)) row << m["recovered"] << " / " << m["reference_size"];
  row << "</td>";
  return row.str();
}

}  // namespace

std::string explorer_path_for(const std::string& json_path) {
  const std::string suffix = ".json";
  if (json_path.size() > suffix.size() &&
      json_path.compare(json_path.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return json_path.substr(0, json_path.size() - suffix.size()) + ".html";
  }
  return json_path + ".html";
}

std::size_t write_explorer_index(const std::string& dir, const std::string& title) {
  std::vector<fs::path> pages;
  std::error_code error;
  for (fs::recursive_directory_iterator it(dir, error), end; !error && it != end;
       it.increment(error)) {
    const fs::path& p = it->path();
    if (p.extension() == ".html" && p.filename() != "index.html") pages.push_back(p);
  }
  if (pages.empty()) return 0;
  std::sort(pages.begin(), pages.end());
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
       << escaped(title)
       << "</title>\n<style>body{font-family:system-ui,sans-serif;margin:1em auto;"
       << "max-width:1000px}table{border-collapse:collapse}td,th{padding:.2em .6em;"
       << "border-bottom:1px solid #e2e8f0;text-align:left}</style>\n</head>\n<body>\n<h1>"
       << escaped(title) << "</h1>\n<p>" << pages.size()
       << " front explorer pages, one per extraction (libmofb, docs/explorer.md).</p>\n"
       << "<table>\n<tr><th>page</th><th>environment</th><th>hypervolume</th><th>recovered</th></"
          "tr>\n";
  for (const fs::path& page : pages) {
    const std::string link = fs::relative(page, dir).generic_string();
    fs::path json_path = page;
    json_path.replace_extension(".json");
    html << "<tr><td><a href=\"" << escaped(link) << "\">" << escaped(link) << "</a></td>"
         << summary_cells(json_path) << "</tr>\n";
  }
  html << "</table>\n</body>\n</html>\n";
  mofb_cli::write_text_file_atomically((fs::path(dir) / "index.html").string(), html.str());
  return pages.size();
}

}  // namespace mofb_reproduce
