// The experiments of `mofb-reproduce discrete`, one per file: the seed paper's DST and Fruit
// Tree protocol (seed_paper.cpp), the budget curve (budget_curve.cpp) and the harder
// benchmarks (harder.cpp). Each runs its tasks in `context` and writes its results through it.
#pragma once

#include "reproduce_context.h"
#include "reproduce_options.h"

namespace mofb_reproduce {

void run_seed_paper(const ReproduceOptions& o, ReproduceContext& context);
void run_budget_curve(const ReproduceOptions& o, ReproduceContext& context);
void run_harder(const ReproduceOptions& o, ReproduceContext& context);

}  // namespace mofb_reproduce
