// Named access to ActorHyperparameters, with documented defaults and bounds: the continuous
// agent's table, in the same form as the discrete agent's (core/fb/hyperparameters.h).
#pragma once

#include <string>
#include <vector>

#include "core/actor/actor_config.h"
#include "core/fb/hyperparameters.h"

namespace mofb::core {

// Every named hyperparameter of the continuous agent, in a fixed order.
const std::vector<HyperparameterInfo>& actor_hyperparameter_table();
// The entry for `name`; Error(not_found) for an unknown name.
const HyperparameterInfo& actor_hyperparameter_info(const std::string& name);
double get_actor_hyperparameter(const ActorHyperparameters& hp, const std::string& name);
// check_hyperparameter_value, then stores it.
void set_actor_hyperparameter(ActorHyperparameters& hp, const std::string& name, double value);

}  // namespace mofb::core
