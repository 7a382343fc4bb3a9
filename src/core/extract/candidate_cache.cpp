#include "core/extract/candidate_cache.h"

#include <algorithm>
#include <utility>

#include "core/util/error.h"

namespace mofb::core {

CandidateCache::CandidateCache(std::size_t z_dim, std::size_t reward_dim, bool select_discounted)
    : z_dim_(z_dim), reward_dim_(reward_dim), select_discounted_(select_discounted) {}

std::size_t CandidateCache::add(const std::vector<double>& z, std::vector<CandidateRoute> routes) {
  const std::size_t first = size(), count = z.size() / z_dim_;
  require(routes.empty() || routes.size() == count, ErrorKind::internal,
          "one route per added candidate");
  latents_.insert(latents_.end(), z.begin(), z.end());
  estimates_.resize(first + count);
  if (routes.empty()) {
    routes_.resize(first + count);
  } else {
    for (auto& r : routes) routes_.push_back(std::move(r));
  }
  return first;
}

bool CandidateCache::gather(const std::vector<std::size_t>& which, std::vector<double>& z,
                            std::vector<const CandidateRoute*>& routes) const {
  z.resize(which.size() * z_dim_);
  routes.assign(which.size(), nullptr);
  bool composite = false;
  for (std::size_t k = 0; k < which.size(); ++k) {
    std::copy_n(latent(which[k]), z_dim_, z.data() + k * z_dim_);
    if (routes_[which[k]].empty()) continue;
    routes[k] = &routes_[which[k]];
    composite = true;
  }
  return composite;
}

void CandidateCache::set_pool(PoolData pool, std::vector<double> embeddings) {
  require(!has_pool_, ErrorKind::internal, "the pool is collected once");
  pool_ = std::move(pool);
  pool_embeddings_ = std::move(embeddings);
  has_pool_ = true;
}

void CandidateCache::forget_pool() {
  const std::uint64_t steps = total_env_steps_;
  *this = CandidateCache(z_dim_, reward_dim_, select_discounted_);
  total_env_steps_ = steps;
}

void CandidateCache::add_route_candidates(const std::vector<double>& z,
                                          std::vector<CandidateRoute> routes) {
  num_route_candidates_ = routes.size();
  if (!routes.empty()) add(z, std::move(routes));
}

std::size_t CandidateCache::embedding_candidate(const std::vector<double>& key) const {
  const auto it = embedding_candidate_.find(key);
  return it == embedding_candidate_.end() ? kNoCandidate : it->second;
}

std::size_t CandidateCache::add_embedding_candidate(std::vector<double> key,
                                                    const std::vector<double>& z) {
  const std::size_t i = add(z);
  embedding_candidate_.emplace(std::move(key), i);
  return i;
}

void CandidateCache::store_estimate(std::size_t i, bool prescore, const double* undiscounted,
                                    const double* discounted, std::uint64_t steps) {
  CandidateEstimate& e = estimates_.at(i);
  if (prescore) {
    if (e.prescored) return;
    e.prescore.assign(undiscounted, undiscounted + reward_dim_);
    e.prescore_steps = steps;
    e.prescored = true;
  } else {
    if (e.full) return;
    e.undiscounted.assign(undiscounted, undiscounted + reward_dim_);
    e.discounted.assign(discounted, discounted + reward_dim_);
    e.steps = steps;
    e.full = true;
  }
}

void CandidateCache::store_evaluation(std::size_t i, const double* undiscounted,
                                      const double* discounted) {
  CandidateEstimate& e = estimates_.at(i);
  if (e.evaluated) return;
  e.eval.assign(undiscounted, undiscounted + reward_dim_);
  e.eval_discounted.assign(discounted, discounted + reward_dim_);
  e.evaluated = true;
}

void CandidateCache::reuse_estimate_as_evaluation(std::size_t i) {
  const CandidateEstimate& e = estimates_.at(i);
  require(e.full, ErrorKind::internal, "an evaluation reuses a full estimate");
  store_evaluation(i, e.undiscounted.data(), e.discounted.data());
}

const std::vector<std::size_t>& CandidateCache::distinct_candidates(
    const std::vector<std::size_t>& objectives, std::size_t n) {
  DistinctCache& cache = distinct_;
  if (cache.objectives == objectives && cache.candidates == n) return cache.representatives;
  const std::size_t dim = objectives.size();
  auto value = [&](std::size_t i, std::size_t k) {
    return k < dim ? estimates_[i].undiscounted[objectives[k]]
                   : estimates_[i].discounted[objectives[k - dim]];
  };
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i) {
    if (estimates_[i].full) order.push_back(i);
  }
  auto same = [&](std::size_t a, std::size_t b) {
    for (std::size_t k = 0; k < 2 * dim; ++k) {
      if (value(a, k) != value(b, k)) return false;
    }
    return true;
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    for (std::size_t k = 0; k < 2 * dim; ++k) {
      const double x = value(a, k), y = value(b, k);
      if (x != y) return x < y;
    }
    return a < b;  // the lowest index first within a group
  });
  cache.representatives.clear();
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || !same(order[k - 1], order[k])) cache.representatives.push_back(order[k]);
  }
  std::sort(cache.representatives.begin(), cache.representatives.end());
  cache.objectives = objectives;
  cache.candidates = n;
  return cache.representatives;
}

}  // namespace mofb::core
