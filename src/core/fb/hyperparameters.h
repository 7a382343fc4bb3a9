// Named access to FbHyperparameters, with documented defaults and bounds, so that the C API,
// the CLI and the bindings share one table instead of one switch each.
#pragma once

#include <cstddef>
#include <cstdint>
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

// A named field of a hyperparameter struct H (FbHyperparameters, ActorHyperparameters): a
// pointer to it, with its type. A TwinReduction reads as 1 for the mean and 0 for the minimum.
template <class H>
struct HyperparameterField {
  double H::*real = nullptr;
  std::size_t H::*size = nullptr;
  std::uint64_t H::*count = nullptr;
  bool H::*flag = nullptr;
  TwinReduction H::*reduction = nullptr;
};

template <class H>
double read_field(const H& hp, const HyperparameterField<H>& f) {
  if (f.real) return hp.*f.real;
  if (f.size) return static_cast<double>(hp.*f.size);
  if (f.count) return static_cast<double>(hp.*f.count);
  if (f.flag) return hp.*f.flag ? 1.0 : 0.0;
  return hp.*f.reduction == TwinReduction::mean ? 1.0 : 0.0;
}

// Stores a value check_hyperparameter_value accepted.
template <class H>
void write_field(H& hp, const HyperparameterField<H>& f, double value) {
  if (f.real)
    hp.*f.real = value;
  else if (f.size)
    hp.*f.size = static_cast<std::size_t>(value);
  else if (f.count)
    hp.*f.count = static_cast<std::uint64_t>(value);
  else if (f.flag)
    hp.*f.flag = value != 0.0;
  else
    hp.*f.reduction = value != 0.0 ? TwinReduction::mean : TwinReduction::min;
}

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
