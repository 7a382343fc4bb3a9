#include "task_scheduler.h"

namespace mofb_reproduce {
namespace {

// A record keeps the reference point, which the result files leave out: a replayed harder
// benchmark needs it for the reference front's hypervolume.
nlohmann::json outcome_record_json(const Outcome& o) {
  nlohmann::json j = outcome_json(o);
  j["hv_reference"] = o.hv_reference;
  return j;
}

Outcome outcome_from_record_json(const nlohmann::json& j) {
  Outcome o;
  o.recovered = j.at("recovered").get<uint64_t>();
  o.archive_recovered = j.at("archive_recovered").get<uint64_t>();
  o.reference_size = j.at("reference_size").get<uint64_t>();
  o.candidates = j.at("candidates").get<uint64_t>();
  o.hypervolume = j.at("hypervolume").get<double>();
  o.archive_hypervolume = j.at("archive_hypervolume").get<double>();
  o.env_steps = j.at("env_steps").get<uint64_t>();
  o.seconds = j.at("seconds").get<double>();
  o.hv_reference = j.at("hv_reference").get<std::vector<double>>();
  return o;
}

}  // namespace

nlohmann::json task_record_json(const TaskRecord& record) {
  nlohmann::json outcomes = nlohmann::json::array();
  for (const Outcome& o : record.outcomes) outcomes.push_back(outcome_record_json(o));
  return {{"pretrain_seconds", record.pretrain_seconds},
          {"agent_log", record.agent_log},
          {"outcomes", outcomes}};
}

TaskRecord task_record_from_json(const nlohmann::json& j) {
  TaskRecord record;
  record.pretrain_seconds = j.at("pretrain_seconds").get<double>();
  record.agent_log = j.at("agent_log").get<std::vector<std::string>>();
  for (const nlohmann::json& o : j.at("outcomes")) {
    record.outcomes.push_back(outcome_from_record_json(o));
  }
  return record;
}

}  // namespace mofb_reproduce
