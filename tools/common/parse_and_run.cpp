#include "parse_and_run.h"

#include <exception>
#include <iostream>

#include <mofb.hpp>

namespace mofb_cli {

int parse_and_run(CLI::App& app, int argc, char** argv, const std::string& tool) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const mofb::Error& e) {
    std::cerr << tool << ": error: " << e.what() << " (" << mofb_status_str(e.status()) << ")\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace mofb_cli
