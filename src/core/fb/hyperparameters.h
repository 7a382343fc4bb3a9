// Named access to FbHyperparameters, with documented defaults and bounds, so that the C API,
// the CLI and the bindings share one table instead of one switch each.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/fb/config.h"

namespace mofb::core {

struct HyperparameterInfo {
  const char* name;
  double default_value;
  double min_value;  // inclusive
  double max_value;  // inclusive
  bool integer;      // must be a whole number
  const char* description;
};

// Every named hyperparameter, in a fixed order.
const std::vector<HyperparameterInfo>& hyperparameter_table();

// The entry for `name`; throws Error(not_found) for an unknown name.
const HyperparameterInfo& hyperparameter_info(const std::string& name);

double get_hyperparameter(const FbHyperparameters& hp, const std::string& name);

// Error(invalid_argument) for a non-finite value or a fraction where the entry needs a whole
// number, Error(out_of_range) outside its bounds; the message names the hyperparameter.
void check_hyperparameter_value(const HyperparameterInfo& info, double value);

// Validates `value` against the entry's bounds (Error(out_of_range) or invalid_argument for
// NaN / a fraction where a whole number is needed) and stores it.
void set_hyperparameter(FbHyperparameters& hp, const std::string& name, double value);

}  // namespace mofb::core
