#include "results.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "explorer_index.h"
#include "output.h"

namespace mofb_reproduce {

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::pair<double, double> mean_std(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  return {mean, v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0};
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void make_dir(const std::string& path) {
  std::string partial;
  std::stringstream parts(path);
  std::string piece;
  if (!path.empty() && path[0] == '/') partial = "/";
  while (std::getline(parts, piece, '/')) {
    if (piece.empty()) continue;
    partial += piece + "/";
    ::mkdir(partial.c_str(), 0755);
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw std::runtime_error("cannot create the directory '" + path + "'");
  }
}

void run_plot_script(const std::string& script_name, const std::string& args, bool quiet) {
  std::string script;
  for (const std::string dir : {MOFB_SOURCE_SCRIPT_DIR, MOFB_INSTALLED_SCRIPT_DIR}) {
    if (file_exists(dir + "/" + script_name)) {
      script = dir + "/" + script_name;
      break;
    }
  }
  const std::string probe = "/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1";
  if (script.empty() || std::system(probe.c_str()) != 0) {
    std::cerr << "plots skipped: needs /usr/bin/python3 with python3-matplotlib and " << script_name
              << "\n";
    return;
  }
  const std::string command =
      "/usr/bin/python3 '" + script + "' " + args + " > /dev/null" + (quiet ? " 2>&1" : "");
  if (std::system(command.c_str()) != 0) std::cerr << "plots: " << script << " failed\n";
}

void finish_results(const ReproduceOptions& o, const ReproduceContext& context,
                    const std::string& stem, nlohmann::json& doc, const std::string& markdown,
                    const std::string& plot_script, const std::string& plot_args,
                    const std::string& plot_note, std::chrono::steady_clock::time_point start) {
  if (!context.writes_outputs()) return;  // the first pass of an MPI run: rank 0 writes them later
  doc["wall_seconds"] = seconds_since(start);
  mofb_cli::write_text_file_atomically(o.out + "/" + stem + ".json", doc.dump(2) + "\n");
  mofb_cli::write_text_file_atomically(o.out + "/" + stem + ".md", markdown);
  std::cout << markdown;
  if (o.plots) run_plot_script(plot_script, plot_args, o.quiet);
  const std::size_t pages =
      o.explorer ? write_explorer_index(o.out, "libmofb reproduction: " + stem) : 0;
  std::cout << "\nwall time " << fixed(seconds_since(start), 1) << " s; results in " << o.out << "/"
            << stem << ".{md,json" << (o.plots ? plot_note : std::string("}")) << '\n';
  if (pages != 0) {
    std::cout << "front explorer: " << o.out << "/index.html links " << pages << " pages\n";
  }
}

}  // namespace mofb_reproduce
