#include "reactive/transport/protocol.h"

#include <fmt/format.h>

#include <array>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "core/json_reader.h"

namespace mars::reactive {

using nlohmann::json;

namespace {

// The members of one message's body, each read once with its key in any error.
class BodyReader {
 public:
  explicit BodyReader(const Message& m)
      : in_(fmt::format("the {} {} from {}", message_kind_name(m.kind), m.id, m.from)),
        body_(m.body) {
    in_.object(body_, "body");
  }
  bool has(const char* name) const { return in_.find(body_, name, "body") != nullptr; }
  std::string string(const char* name, const std::string& otherwise = {}) const {
    const json* v = in_.find(body_, name, "body");
    return v ? in_.string(*v, key(name)) : otherwise;
  }
  long long integer64(const char* name, long long otherwise) const {
    const json* v = in_.find(body_, name, "body");
    return v ? in_.integer64(*v, key(name)) : otherwise;
  }
  std::optional<int> integer(const char* name) const {
    const json* v = in_.find(body_, name, "body");
    if (!v) return std::nullopt;
    return in_.integer(*v, key(name));
  }
  bool boolean(const char* name, bool otherwise) const {
    const json* v = in_.find(body_, name, "body");
    return v ? in_.boolean(*v, key(name)) : otherwise;
  }
  std::optional<std::vector<std::string>> strings_if(const char* name) const {
    const json* v = in_.find(body_, name, "body");
    if (!v) return std::nullopt;
    const json& list = in_.array(*v, key(name));
    std::vector<std::string> out;
    out.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i)
      out.push_back(in_.string(list[i], json_index(key(name), i)));
    return out;
  }
  std::vector<std::string> strings(const char* name) const {
    return strings_if(name).value_or(std::vector<std::string>{});
  }
  // body.time: numbers by name; anything else there is an error too.
  Timings time() const {
    Timings out;
    const json* v = in_.find(body_, "time", "body");
    if (!v) return out;
    for (const auto& [name, value] : in_.object(*v, "body.time").items())
      out[name] = in_.number(value, json_key("body.time", name));
    return out;
  }
  // A member that must be an array, or null when it is missing.
  const json* member_array(const char* name) const {
    const json* v = in_.find(body_, name, "body");
    return v ? &in_.array(*v, key(name)) : nullptr;
  }
  // A member that must be an object, or null when it is missing.
  const json* object(const char* name) const {
    const json* v = in_.find(body_, name, "body");
    return v ? &in_.object(*v, key(name)) : nullptr;
  }
  // A word of the protocol: one of `all` by name; `otherwise` when missing (none: the
  // member is required).
  template <typename Word, std::size_t N, typename Name>
  Word word(const char* name, const std::array<Word, N>& all, Name name_of,
            std::type_identity_t<std::optional<Word>> otherwise) const {
    return word_in(body_, "body", name, all, name_of, otherwise);
  }
  template <typename Word, std::size_t N, typename Name>
  Word word_in(const json& object, const std::string& where, const char* name,
               const std::array<Word, N>& all, Name name_of,
               std::type_identity_t<std::optional<Word>> otherwise) const {
    const json* v = in_.find(object, name, where);
    if (!v) {
      if (otherwise) return *otherwise;
      in_.member(object, name, where);  // throws: missing
    }
    const std::string text = in_.string(*v, json_key(where, name));
    if (const auto w = word_named(text, all, name_of)) return *w;
    std::string names;
    for (Word w : all)
      if (*name_of(w)) names += fmt::format("{}{}", names.empty() ? "" : ", ", name_of(w));
    in_.fail(json_key(where, name), fmt::format("'{}' is not one of {}", text, names));
  }
  static std::string key(const char* name) { return json_key("body", name); }
  const JsonReader& in() const { return in_; }

 private:
  JsonReader in_;
  const json& body_;
};

void put_time(json& body, const Timings& time) {
  if (time.empty()) return;
  json t = json::object();
  for (const auto& [name, value] : time) t[name] = value;
  body["time"] = std::move(t);
}

}  // namespace

TickBody read_tick(const Message& m) { return {BodyReader(m).strings("atoms")}; }

TurnBody read_turn(const Message& m) {
  return {BodyReader(m).word("phase", kAllTurnPhases, turn_phase_name, std::nullopt)};
}

ActBody read_act(const Message& m) {
  const BodyReader b(m);
  return {b.string("action"), b.integer64("cost", 0)};
}

SensedBody read_sensed(const Message& m) {
  const BodyReader b(m);
  return {b.string("action"), b.strings("atoms")};
}

ObservationBody read_observation(const Message& m) {
  const BodyReader b(m);
  ObservationBody out{b.string("action"), std::nullopt, b.strings_if("atoms"), b.integer("step")};
  if (b.has("effect"))
    out.effect = b.word("effect", kAllStepEffects, step_effect_name, std::nullopt);
  return out;
}

DiscrepancyBody read_discrepancy(const Message& m) { return {BodyReader(m).string("what")}; }

RecoveryBody read_recovery(const Message& m) {
  const BodyReader b(m);
  RecoveryBody out{b.word("by", kAllRecoveryBy, recovery_by_name, std::nullopt),
                   b.strings("actions"),
                   b.integer("resume_step"),
                   b.string("helper"),
                   b.strings("plan"),
                   b.strings_if("state"),
                   {}};
  if (const json* skipped = b.member_array("skipped")) {
    const JsonReader& in = b.in();
    for (std::size_t i = 0; i < skipped->size(); ++i) {
      const std::string key = json_index("body.skipped", i);
      const json& s = in.object((*skipped)[i], key);
      out.skipped.push_back({in.integer(in.member(s, "step", key), json_key(key, "step")),
                             in.string(in.member(s, "action", key), json_key(key, "action")),
                             in.string(in.member(s, "why", key), json_key(key, "why"))});
    }
  }
  return out;
}

HelpRequestBody read_help_request(const Message& m) {
  const BodyReader b(m);
  return {b.string("request"), b.strings("fluents"), b.strings("state")};
}

HelpAnswerBody read_help_answer(const Message& m) {
  const BodyReader b(m);
  HelpAnswerBody out;
  out.request = b.string("request");
  out.answer = b.word("answer", kAllHelpVerdicts, verdict_name, HelpVerdict::Cannot);
  out.reason = b.string("reason");
  out.time = b.time();
  if (b.has("path") || b.has("total_cost")) {
    HelpAnswerBody::Offer offer;
    offer.path = b.strings("path");
    offer.path_cost = b.integer64("path_cost", 0);
    offer.total_cost = b.integer64("total_cost", -1);
    offer.rejoins = b.boolean("rejoins", false);
    offer.back = b.strings("back");
    offer.resume_step = b.integer("resume_step");
    out.offer = std::move(offer);
  }
  return out;
}

ReplanRequestBody read_replan_request(const Message& m) {
  const BodyReader b(m);
  return {b.word("reason", kAllReplanReasons, replan_reason_name, ReplanReason::None),
          b.string("what"), b.strings("without")};
}

NewPlanBody read_new_plan(const Message& m) {
  const BodyReader b(m);
  return {b.strings("plan"), b.integer64("cost", 0), b.strings_if("state"), b.strings("without"),
          b.integer64("expanded", -1)};
}

EventBody read_event(const Message& m) {
  const BodyReader b(m);
  return {b.string("atom"), b.boolean("value", false), b.string("cause"),  b.string("refused"),
          b.string("why"),  b.string("executor"),      b.string("action"), b.string("outcome")};
}

TickDoneBody read_tick_done(const Message& m) {
  const BodyReader b(m);
  TickDoneBody out;
  if (const json* f = b.object("failure")) {
    const JsonReader& in = b.in();
    const std::string key = BodyReader::key("failure");
    const auto text = [&](const char* name, const char* otherwise) {
      const json* v = in.find(*f, name, key);
      return v ? in.string(*v, json_key(key, name)) : std::string(otherwise);
    };
    out.failure =
        FailureReport{text("what", ""),
                      b.word_in(*f, key, "fixed_by", kAllFixedBy, fixed_by_name, FixedBy::NotFixed),
                      text("reason", "")};
  }
  out.report = b.has("report");
  out.time = b.time();
  out.state = b.word("state", kAllTickStates, tick_state_name, TickState::None);
  out.orders = b.strings("orders");
  return out;
}

StopBody read_stop(const Message& m) { return {BodyReader(m).string("status")}; }

json to_body(const TickBody& b) { return {{"atoms", b.atoms}}; }

json to_body(const TurnBody& b) { return {{"phase", turn_phase_name(b.phase)}}; }

json to_body(const ActBody& b) { return {{"action", b.action}, {"cost", b.cost}}; }

json to_body(const SensedBody& b) { return {{"action", b.action}, {"atoms", b.atoms}}; }

json to_body(const ObservationBody& b) {
  json out = {{"action", b.action}};
  if (b.effect) out["effect"] = step_effect_name(*b.effect);
  if (b.atoms) out["atoms"] = *b.atoms;
  if (b.step) out["step"] = *b.step;
  return out;
}

json to_body(const DiscrepancyBody& b) { return {{"what", b.what}}; }

json to_body(const RecoveryBody& b) {
  json out = {{"by", recovery_by_name(b.by)}, {"actions", b.actions}};
  if (b.resume_step) out["resume_step"] = *b.resume_step;
  if (!b.helper.empty()) out["helper"] = b.helper;
  if (!b.plan.empty() || b.state) out["plan"] = b.plan;
  if (b.state) out["state"] = *b.state;
  if (!b.skipped.empty()) {
    json skipped = json::array();
    for (const SkippedStep& s : b.skipped)
      skipped.push_back({{"step", s.step}, {"action", s.action}, {"why", s.why}});
    out["skipped"] = std::move(skipped);
  }
  return out;
}

json to_body(const HelpRequestBody& b) {
  return {{"request", b.request}, {"fluents", b.fluents}, {"state", b.state}};
}

json to_body(const HelpAnswerBody& b) {
  json out = {{"request", b.request}, {"answer", verdict_name(b.answer)}};
  if (b.offer) {
    out["path"] = b.offer->path;
    out["path_cost"] = b.offer->path_cost;
    out["total_cost"] = b.offer->total_cost;
    out["rejoins"] = b.offer->rejoins;
    if (b.offer->rejoins) out["back"] = b.offer->back;
    if (b.offer->resume_step) out["resume_step"] = *b.offer->resume_step;
  }
  if (!b.reason.empty()) out["reason"] = b.reason;
  put_time(out, b.time);
  return out;
}

json to_body(const ReplanRequestBody& b) {
  json out = json::object();
  if (b.reason != ReplanReason::None) out["reason"] = replan_reason_name(b.reason);
  if (!b.what.empty()) out["what"] = b.what;
  if (!b.without.empty()) out["without"] = b.without;
  return out;
}

json to_body(const NewPlanBody& b) {
  json out = {{"plan", b.plan}, {"cost", b.cost}};
  if (b.state) out["state"] = *b.state;
  if (!b.without.empty()) out["without"] = b.without;
  if (b.expanded >= 0) out["expanded"] = b.expanded;
  return out;
}

json to_body(const EventBody& b) {
  if (!b.executor.empty())
    return {{"executor", b.executor}, {"action", b.action}, {"outcome", b.outcome}, {"why", b.why}};
  if (!b.refused.empty()) return {{"refused", b.refused}, {"why", b.why}};
  return {{"atom", b.atom}, {"value", b.value}, {"cause", b.cause}};
}

json to_body(const TickDoneBody& b) {
  json out = json::object();
  if (b.failure)
    out["failure"] = {{"what", b.failure->what},
                      {"fixed_by", fixed_by_name(b.failure->fixed_by)},
                      {"reason", b.failure->reason}};
  if (b.report) out["report"] = json::object();
  if (b.state != TickState::None) out["state"] = tick_state_name(b.state);
  if (!b.orders.empty()) out["orders"] = b.orders;
  put_time(out, b.time);
  return out;
}

json to_body(const StopBody& b) { return {{"status", b.status}}; }

}  // namespace mars::reactive
