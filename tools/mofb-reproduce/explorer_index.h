// The front explorer pages of a reproduction: each result's page beside its JSON, and an index
// page that links them all (docs/explorer.md).
#pragma once

#include <string>

namespace mofb_reproduce {

// NAME.json -> NAME.html (any other path gets .html appended).
std::string explorer_path_for(const std::string& json_path);

// Writes DIR/index.html (atomically): a table linking every explorer page under DIR, with the
// environment and selected front's hypervolume and recovery read from the JSON beside it.
// Returns the number of pages linked; writes nothing and returns 0 when there is none.
std::size_t write_explorer_index(const std::string& dir, const std::string& title);

}  // namespace mofb_reproduce
