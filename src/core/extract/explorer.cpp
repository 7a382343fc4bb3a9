#include "core/extract/explorer.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string_view>

#include "core/extract/names.h"
#include "core/extract/report.h"
#include "core/pareto/dominance.h"
#include "core/util/error.h"

// The page's parts, compiled in from web/explorer by cmake/embed_files.cmake.
namespace mofb::core::explorer_assets {
extern const char page[];
extern const char script[];
extern const char style[];
}  // namespace mofb::core::explorer_assets

namespace mofb::core {
namespace {

using nlohmann::json;

// The candidates the page re-selects among, one per distinct estimate, in the order the
// library's selection visits them.
struct Choices {
  std::vector<std::size_t> first;          // candidate index
  std::vector<std::vector<double>> value;  // its estimate over the objectives
  std::size_t distinct = 0;                // before keeping only the non-dominated ones
  bool complete = true;
  bool exact = true;  // the weights all chose from this list
};

Choices choices_of(const ExtractionJob& job, std::size_t max_choices) {
  const auto& r = job.results();
  Choices c;
  std::vector<std::size_t> list = r.shared_choices;
  if (list.empty()) {
    // Each weight had its own list: the page offers every estimated candidate, one per value.
    c.exact = false;
    std::map<std::vector<double>, std::size_t> seen;
    for (std::size_t i = 0; i < job.num_candidates(); ++i) {
      const std::vector<double>& v = job.candidate_selection_returns(i);
      if (!v.empty() && seen.emplace(project(v, r.objectives), i).second) list.push_back(i);
    }
  }
  c.distinct = list.size();
  PointSet values(r.objectives.size());
  for (std::size_t i : list)
    values.push_back(project(job.candidate_selection_returns(i), r.objectives).data());
  std::vector<std::size_t> keep(list.size());
  for (std::size_t k = 0; k < keep.size(); ++k) keep[k] = k;
  if (list.size() > max_choices) {
    keep = nondominated_indices(values);
    c.complete = false;
    require(keep.size() <= max_choices, ErrorKind::out_of_range, [&] {
      return "the job has " + std::to_string(keep.size()) +
             " non-dominated distinct candidate estimates, more than the page's cap of " +
             std::to_string(max_choices);
    });
  }
  for (std::size_t k : keep) {
    c.first.push_back(list[k]);
    c.value.emplace_back(values.point(k), values.point(k) + values.dim);
  }
  return c;
}

json utility_json(const ExtractionJob& job) {
  const Utility& set = job.utility();
  const Utility& resolved = job.resolved_utility();
  json u;
  u["kind"] = utility_kind_name(set.kind());
  u["automatic"] = set.kind() == UtilityKind::chebyshev && set.reference().empty();
  u["reference"] = resolved.reference();
  u["scale"] = resolved.scale().empty() ? json(nullptr) : json(resolved.scale());
  return u;
}

json layout_json(const EnvLayout& layout) {
  if (layout.kind == EnvLayout::Kind::none) return nullptr;
  json marks = json::array();
  for (const EnvLayout::Mark& m : layout.marks) {
    marks.push_back({{"row", m.row}, {"col", m.col}, {"label", m.label}, {"terminal", m.terminal}});
  }
  return {{"kind", layout.kind == EnvLayout::Kind::grid ? "grid" : "tree"},
          {"rows", layout.rows},
          {"cols", layout.cols},
          {"walls", layout.walls},
          {"marks", marks}};
}

// A trace with its return curve down-sampled to at most max_points points (the first and
// last step always among them).
json trace_json(const EpisodeTrace& trace, std::size_t reward_dim, std::size_t max_points) {
  const std::size_t steps = reward_dim == 0 ? 0 : trace.rewards.size() / reward_dim;
  std::vector<std::size_t> at;
  const std::size_t points = std::min(steps + 1, std::max<std::size_t>(max_points, 2));
  for (std::size_t p = 0; p < points; ++p) {
    at.push_back(points == 1 ? 0 : (p * steps + (points - 1) / 2) / (points - 1));
  }
  json returns = json::array();
  std::vector<double> sum(reward_dim, 0.0);
  std::size_t step = 0;
  for (std::size_t t : at) {
    for (; step < t; ++step) {
      for (std::size_t j = 0; j < reward_dim; ++j) sum[j] += trace.rewards[step * reward_dim + j];
    }
    returns.push_back(sum);
  }
  return {{"steps", steps}, {"positions", trace.positions}, {"at", at}, {"returns", returns}};
}

std::string hex64(std::uint64_t v) {
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

// JSON inside <script>: "</script" or "<!--" in a string would change how the page parses, so
// every '<' (which JSON has only inside strings) is written as the escape \u003c.
std::string script_safe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    if (ch == '<') {
      out += "\\u003c";
    } else {
      out += ch;
    }
  }
  return out;
}

// The template with each @MOFB_<NAME>@ slot replaced by its value, in one pass over the
// template, so that no value (an environment's name, say) is ever read as a slot.
std::string render(std::string_view page, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t done = 0;
  for (std::size_t at = page.find("@MOFB_"); at != std::string_view::npos;
       at = page.find("@MOFB_", done)) {
    const std::size_t end = page.find('@', at + 1);
    require(end != std::string_view::npos, ErrorKind::internal,
            "the explorer's page has an unclosed slot");
    const auto value = values.find(std::string(page.substr(at + 6, end - at - 6)));
    require(value != values.end(), ErrorKind::internal, "the explorer's page has an unknown slot");
    out.append(page.substr(done, at - done));
    out += value->second;
    done = end + 1;
  }
  out.append(page.substr(done));
  return out;
}

// What produced the page: the environment, the objectives scored and the agent.
json provenance(const ExtractionJob& job, const ExplorerOptions& options, json data) {
  const auto& r = job.results();
  const EnvSpec& spec = job.environment_spec();
  data["library_version"] = options.library_version;
  data["environment"] = spec.name;
  data["objectives"] = r.objectives;
  std::vector<std::string> scored;
  for (std::size_t o : r.objectives) scored.push_back(spec.objective_names[o]);
  data["scored_names"] = scored;
  data["deterministic"] = job.environment_deterministic();
  const AgentSummary agent = job.policies().summary();
  data["agent"] = {{"kind", agent.kind},           {"z_dim", job.z_dim()},
                   {"env_steps", agent.env_steps}, {"updates", agent.updates},
                   {"episodes", agent.episodes},   {"fingerprint", hex64(agent.fingerprint)}};
  return data;
}

// What the page re-selects from: the distinct candidate estimates and the job's rule.
json selection_json(const ExtractionJob& job, const Choices& choices) {
  const auto& r = job.results();
  json groups = json::array();
  for (std::size_t g = 0; g < choices.first.size(); ++g) {
    const std::vector<double>* eval = job.candidate_evaluation(choices.first[g]);
    groups.push_back({{"first", choices.first[g]},
                      {"returns", choices.value[g]},
                      {"evaluated", eval ? json(project(*eval, r.objectives)) : json(nullptr)}});
  }
  std::string note;
  if (!choices.exact) {
    note =
        "Each weight of this job chose from its own list (reward embeddings, subsets or "
        "two-stage top-k): the page re-selects among every estimated candidate, so its "
        "choices can differ from the job's.";
  }
  if (job.utility().kind() == UtilityKind::callback) {
    note += std::string(note.empty() ? "" : " ") +
            "The job used the caller's utility function, which the page cannot run: it offers "
            "the linear and Chebyshev utilities.";
  }
  return {{"returns", job.config().select_discounted ? "discounted" : "undiscounted"},
          {"utility", utility_json(job)},
          {"normalisation", normalisation_name(job.config().normalisation)},
          {"exact", choices.exact && job.utility().kind() != UtilityKind::callback},
          {"note", note},
          {"groups", groups},
          {"complete", choices.complete},
          {"distinct_total", choices.distinct}};
}

// The traced episodes: the selections first, then the non-dominated choices, up to
// max_traces; sets data's "traces" and "traces_note".
void add_traces(const ExtractionJob& job, const ExplorerOptions& options, const Choices& choices,
                json& data, std::uint64_t& trace_steps) {
  const auto& r = job.results();
  std::vector<std::size_t> traced;
  auto add = [&](std::size_t i) {
    if (traced.size() < options.max_traces &&
        std::find(traced.begin(), traced.end(), i) == traced.end())
      traced.push_back(i);
  };
  for (std::size_t i : r.selected) add(i);
  PointSet values(r.objectives.size());
  for (const auto& v : choices.value) values.push_back(v.data());
  for (std::size_t k : nondominated_indices(values)) add(choices.first[k]);
  json traces = json::object();
  trace_steps = 0;
  std::string traces_note;
  if (job.uses_env_in_place()) {
    traces_note = "No episode is traced: the environment cannot be cloned.";
  } else {
    const std::vector<EpisodeTrace> episodes = job.trace_candidates(traced, trace_steps);
    for (std::size_t k = 0; k < traced.size(); ++k) {
      traces[std::to_string(traced[k])] =
          trace_json(episodes[k], job.reward_dim(), options.max_trace_points);
    }
    traces_note = "Traced " + std::to_string(traced.size()) +
                  " candidates' first evaluation episodes (" + std::to_string(trace_steps) +
                  " env steps, not counted in the job's).";
  }
  data["traces"] = traces;
  data["traces_note"] = traces_note;
}

}  // namespace

std::string results_to_html(const ExtractionJob& job, const ExplorerOptions& options,
                            std::uint64_t& trace_steps) {
  json data = provenance(job, options, {{"format", "mofb-front-explorer"}, {"format_version", 1}});
  data["results"] = json::parse(results_to_json(job, options.library_version));
  const Choices choices = choices_of(job, options.max_choices);
  data["selection"] = selection_json(job, choices);
  add_traces(job, options, choices, data, trace_steps);
  data["layout"] = layout_json(job.environment_layout());
  return render(explorer_assets::page,
                {{"TITLE", html_escape("libmofb front explorer: " + job.environment_spec().name)},
                 {"CSS", explorer_assets::style},
                 {"JS", explorer_assets::script},
                 {"DATA", script_safe(data.dump())}});
}

}  // namespace mofb::core
