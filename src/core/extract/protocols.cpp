#include "core/extract/protocols.h"

namespace mofb::core {

void apply_protocol(ExtractionConfig& config, SelectionProtocol protocol) {
  switch (protocol) {
    case SelectionProtocol::whole_pool: {
      const ExtractionConfig defaults;
      config.subset_size = defaults.subset_size;
      config.episodes_per_candidate = defaults.episodes_per_candidate;
      config.eval_episodes = defaults.eval_episodes;
      return;
    }
    case SelectionProtocol::paper:
      config.subset_size = 96;
      config.episodes_per_candidate = 3;
      config.eval_episodes = 20;
      return;
  }
}

}  // namespace mofb::core
