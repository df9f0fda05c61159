#include "reactive/transport/executor_protocol.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/json_reader.h"

namespace mars::reactive {

using nlohmann::json;

std::string hello_line(const ExecutorHello& hello) {
  return json{{"type", "hello"},
              {"protocol", "mars-executor"},
              {"version", kExecutorProtocolVersion},
              {"agents", hello.agents},
              {"team", hello.team},
              {"domain", hello.domain},
              {"problem", hello.problem}}
      .dump();
}

std::string sense_line(const SenseRequest& request) {
  return json{
      {"type", "sense"}, {"id", request.id}, {"tick", request.tick}, {"believed", request.believed}}
      .dump();
}

std::string dispatch_line(const Dispatch& dispatch) {
  return json{{"type", "dispatch"},        {"id", dispatch.id},
              {"tick", dispatch.tick},     {"agent", dispatch.agent},
              {"action", dispatch.action}, {"deadline_s", dispatch.deadline_s}}
      .dump();
}

std::string stop_line(const std::string& status) {
  return json{{"type", "stop"}, {"status", status}}.dump();
}

const char* outcome_name(ActionOutcome outcome) {
  switch (outcome) {
    case ActionOutcome::Done:
      return "done";
    case ActionOutcome::Failed:
      return "failed";
    case ActionOutcome::NoEffect:
      return "no-effect";
  }
  return "?";
}

namespace {

std::vector<std::string> strings_at(const JsonReader& in, const json& root, const char* name) {
  const json* v = in.find(root, name, "");
  if (!v) return {};
  const json& list = in.array(*v, name);
  std::vector<std::string> out;
  out.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back(in.string(list[i], json_index(name, i)));
  return out;
}

Senses senses_of(const JsonReader& in, const json& root) {
  Senses out;
  if (in.find(root, "world", "")) {
    if (in.find(root, "true", "") || in.find(root, "false", ""))
      in.fail("world", "the whole world, or true and false atoms: not both");
    out.world = strings_at(in, root, "world");
    return out;
  }
  out.true_atoms = strings_at(in, root, "true");
  out.false_atoms = strings_at(in, root, "false");
  return out;
}

}  // namespace

std::optional<long long> read_answer_id(const std::string& line) {
  const json root = json::parse(line, nullptr, false);
  if (!root.is_object()) return std::nullopt;
  const auto it = root.find("id");
  if (it == root.end() || !it->is_number_integer()) return std::nullopt;
  return it->get<long long>();
}

ExecutorAnswer read_executor_answer(const std::string& line, const std::string& where) {
  const json root = json::parse(line, nullptr, false);
  if (root.is_discarded())
    throw InputError::in_file(where,
                              fmt::format("an answer that is not JSON: {}",
                                          line.size() > 80 ? line.substr(0, 80) + "..." : line));
  const JsonReader in(where);
  in.object(root, "");
  ExecutorAnswer out;
  const std::string type = in.string(in.member(root, "type", ""), "type");
  if (type == "ready") {
    out.kind = ExecutorAnswer::Kind::Ready;
    out.version = in.integer(in.member(root, "version", ""), "version");
    out.agents = strings_at(in, root, "agents");
    return out;
  }
  if (type != "outcome" && type != "sensed")
    in.fail("type", fmt::format("'{}' is no answer (ready, outcome, sensed)", type));
  out.id = in.integer64(in.member(root, "id", ""), "id");
  out.senses = senses_of(in, root);
  if (type == "sensed") {
    out.kind = ExecutorAnswer::Kind::Sensed;
    return out;
  }
  out.kind = ExecutorAnswer::Kind::Outcome;
  const std::string outcome = in.string(in.member(root, "outcome", ""), "outcome");
  if (outcome == "done")
    out.outcome = ActionOutcome::Done;
  else if (outcome == "failed")
    out.outcome = ActionOutcome::Failed;
  else if (outcome == "no-effect")
    out.outcome = ActionOutcome::NoEffect;
  else
    in.fail("outcome", fmt::format("'{}' is no outcome (done, failed, no-effect)", outcome));
  if (const json* v = in.find(root, "agent", "")) out.agent = in.string(*v, "agent");
  if (const json* v = in.find(root, "action", "")) out.action = in.string(*v, "action");
  if (const json* v = in.find(root, "reason", "")) out.reason = in.string(*v, "reason");
  return out;
}

}  // namespace mars::reactive
