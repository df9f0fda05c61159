#include "reactive/control/run_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/error.h"
#include "reactive/control/run_replay.h"
#include "reactive/transport/protocol.h"

namespace mars::reactive {

namespace {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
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
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// What the run's messages say, gathered per tick and agent.
struct FailureView {
  int tick = 0;
  std::string agent, what;
  FixedBy fixed_by = FixedBy::NotFixed;
  std::string reason, by_whom;
  double deliberation_s = 0;
};
struct HelpView {
  int tick = 0;
  std::string from, to;
  bool request = true;
  std::string text;                          // the fluents asked for, or the answer
  HelpVerdict answer = HelpVerdict::Cannot;  // answers
};
struct EventView {
  int tick = 0;
  std::string agent;  // an executor's trouble: its agent; a world event: ""
  std::string text;
  std::string outcome;  // executor troubles
};
struct PlanView {
  int tick = 0;
  std::string from;
  std::size_t actions = 0;
  long long cost = 0;
};

struct RunStory {
  std::map<std::pair<std::string, int>, std::vector<std::string>> acts;  // (agent, tick)
  std::vector<FailureView> failures;
  std::vector<HelpView> help;
  std::vector<EventView> events;
  std::vector<PlanView> plans;
};

const char* fixed_by_text(FixedBy fixed_by) {
  switch (fixed_by) {
    case FixedBy::Retry:
      return "trying it again";
    case FixedBy::TPrime:
      return "its own T'";
    case FixedBy::Online:
      return "its own online search";
    case FixedBy::OtherAgent:
      return "another agent";
    case FixedBy::Replan:
      return "replanning";
    case FixedBy::NotFixed:
      break;
  }
  return "not fixed";
}

const char* fixed_by_letter(FixedBy fixed_by) {
  switch (fixed_by) {
    case FixedBy::Retry:
      return "A";
    case FixedBy::TPrime:
      return "T";
    case FixedBy::Online:
      return "O";
    case FixedBy::OtherAgent:
      return "H";
    case FixedBy::Replan:
      return "R";
    case FixedBy::NotFixed:
      break;
  }
  return "X";
}

RunStory read_story(const RunReportInput& input) {
  RunStory story;
  // Per (agent, tick), in order: the reason each failure's tick-done gave, and the helper
  // of each recovery by another agent.
  std::map<std::pair<std::string, int>, std::vector<std::string>> reasons, helpers;
  // The world's changes (the acts, the atoms events set) as the replay reads them, by the
  // message each is.
  std::map<std::size_t, WorldChange> changes;
  for (WorldChange& c : world_changes(input.messages))
    if (c.kind != WorldChange::Kind::Tick) changes.emplace(c.message, std::move(c));
  for (std::size_t k = 0; k < input.messages.size(); ++k) {
    const Message& m = input.messages[k];
    if (const auto c = changes.find(k); c != changes.end()) {
      if (c->second.kind == WorldChange::Kind::Act)
        story.acts[{c->second.party, c->second.tick}].push_back(c->second.what);
      else if (m.from == "world")
        story.events.push_back({c->second.tick, "",
                                fmt::format("{} becomes {} ({})", c->second.what,
                                            c->second.value ? "true" : "false", c->second.cause),
                                ""});
      continue;
    }
    try {
      switch (m.kind) {
        case MessageKind::TickDone:
          if (const TickDoneBody done = read_tick_done(m); done.failure)
            reasons[{m.from, m.tick}].push_back(done.failure->reason);
          break;
        case MessageKind::Recovery:
          if (const RecoveryBody r = read_recovery(m); r.by == RecoveryBy::OtherAgent)
            helpers[{m.from, m.tick}].push_back(r.helper);
          break;
        case MessageKind::HelpRequest: {
          const HelpRequestBody h = read_help_request(m);
          std::string fluents;
          for (const std::string& f : h.fluents) fluents += (fluents.empty() ? "" : " ") + f;
          story.help.push_back({m.tick, m.from, m.to, true, fluents, HelpVerdict::Cannot});
          break;
        }
        case MessageKind::HelpAnswer: {
          const HelpAnswerBody h = read_help_answer(m);
          std::string text = verdict_name(h.answer);
          if (!h.reason.empty()) text += ": " + h.reason;
          story.help.push_back({m.tick, m.from, m.to, false, text, h.answer});
          break;
        }
        case MessageKind::NewPlan: {
          const NewPlanBody p = read_new_plan(m);
          story.plans.push_back({m.tick, m.from, p.plan.size(), p.cost});
          break;
        }
        case MessageKind::Event: {
          if (m.from != "world") break;
          const EventBody e = read_event(m);
          if (!e.executor.empty())
            story.events.push_back(
                {m.tick, e.executor,
                 fmt::format("{}'s executor: {} {}{}", e.executor,
                             e.action.empty() ? std::string("sensing") : e.action, e.outcome,
                             e.why.empty() ? "" : ": " + e.why),
                 e.outcome});
          else if (!e.refused.empty())
            story.events.push_back({m.tick, m.to == "all" ? "" : m.to,
                                    fmt::format("the world refuses {}: {}", e.refused, e.why),
                                    "refused"});
          break;
        }
        default:
          break;
      }
    } catch (const InputError&) {
      // A message the parties could not read either: it changed nothing, so it is not drawn.
    }
  }
  std::map<std::pair<std::string, int>, std::size_t> used, helped;
  for (const FailureRecord& f : input.result.failures) {
    FailureView v;
    v.tick = f.tick;
    v.agent = f.agent;
    v.what = f.what;
    v.fixed_by = f.fixed_by;
    v.deliberation_s = f.deliberation_s;
    const std::pair<std::string, int> key{v.agent, v.tick};
    if (const auto it = reasons.find(key); it != reasons.end() && used[key] < it->second.size())
      v.reason = it->second[used[key]++];
    if (v.fixed_by == FixedBy::OtherAgent) {
      const auto it = helpers.find(key);
      v.by_whom = it != helpers.end() && helped[key] < it->second.size()
                      ? it->second[helped[key]++]
                      : std::string("another agent");
    } else if (v.fixed_by == FixedBy::Replan) {
      v.by_whom = v.agent + "'s planning agent";
    } else if (v.fixed_by == FixedBy::Retry || v.fixed_by == FixedBy::TPrime ||
               v.fixed_by == FixedBy::Online) {
      v.by_whom = v.agent + "'s reactive planner";
    }
    story.failures.push_back(v);
  }
  return story;
}

// One figure of the summary, found by its key.
std::string figure(const std::string& key, const std::string& label, const std::string& value) {
  return fmt::format(
      "<div class=\"figure\" data-key=\"{}\"><dt>{}</dt><dd data-value=\"{}\">{}</dd></div>\n",
      escape(key), escape(label), escape(value), escape(value));
}

std::string seconds_text(double seconds) { return fmt::format("{:.3f}", seconds); }

std::string summary_section(const RunReportInput& input) {
  const SimulateResult& r = input.result;
  std::string out = "<section id=\"summary\"><h2>Summary</h2>\n<dl class=\"figures\">\n";
  out += figure("status", "status", r.status());
  out += figure("ticks", "ticks", std::to_string(r.ticks));
  out += figure("makespan", "makespan (first plan)", std::to_string(r.makespan));
  out += figure("failures", "failures", std::to_string(r.failures.size()));
  out += figure("plans_made", "plans made", std::to_string(r.plans_made));
  out += figure("executed_cost", "executed cost", std::to_string(r.executed_cost));
  out += figure("plan_cost", "first plan's cost", std::to_string(r.plan_cost));
  out += figure("preparation_s", "preparation (s)", seconds_text(r.preparation_s));
  out += figure("deliberation_total_s", "deliberation (s)", seconds_text(r.deliberation_total_s()));
  out +=
      figure("rebuild_total_s", "T' rebuilt while running (s)", seconds_text(r.rebuild_total_s()));
  out += "</dl>\n";
  if (!r.reason.empty())
    out += fmt::format("<p class=\"reason\">Why it stopped: {}</p>\n", escape(r.reason));
  out += "<div class=\"tables\">\n";
  out +=
      "<table id=\"fixed-by\"><tr><th>fixed by</th><th>failures</th><th>deliberation "
      "(s)</th></tr>\n";
  // In the paper's order, cheapest means first.
  for (FixedBy fixed : kAllFixedBy) {
    int count = 0;
    double seconds = 0;
    for (const FailureRecord& f : r.failures)
      if (f.fixed_by == fixed) {
        ++count;
        seconds += f.deliberation_s;
      }
    const char* by = fixed_by_name(fixed);
    out += fmt::format("<tr data-fixed-by=\"{}\"><td>{}</td><td>{}</td><td>{}</td></tr>\n", by, by,
                       count, seconds_text(seconds));
  }
  out += "</table>\n";
  out +=
      "<table id=\"per-agent\"><tr><th>agent</th><th>busy ticks</th><th>idle "
      "ticks</th></tr>\n";
  for (const std::string& agent : input.agents) {
    const auto it = r.timeline.find(agent);
    if (it == r.timeline.end()) continue;
    const int busy = SimulateResult::busy_ticks(it->second);
    out +=
        fmt::format("<tr data-agent=\"{}\"><td>{}</td><td>{}</td><td>{}</td></tr>\n", escape(agent),
                    escape(agent), busy, static_cast<int>(it->second.size()) - busy);
  }
  out += "</table>\n";
  return out + "</div></section>\n";
}

struct Geometry {
  int ticks = 1;
  int cell = 24;
  int left = 130;
  int top = 54;          // below the axis and the world's lane
  int lane_height = 50;  // what happened (26), the plan (12), a gap
  int x(int tick) const { return left + tick * cell; }
  // Where a mark goes in a tick's cell: its right end when the cell holds a label too.
  int mark_x(int tick) const { return cell >= 40 ? x(tick) + cell - 10 : x(tick) + cell / 2; }
  int lane_y(int lane) const { return top + lane * lane_height; }
  int width() const { return left + ticks * cell + 20; }
};

const char* cell_class(char c) {
  switch (c) {
    case 'a':
      return "act";
    case 'n':
      return "no-effect";
    case 'f':
      return "failure-tick";
    case 'w':
      return "wait";
    default:
      return "idle";
  }
}

const char* cell_words(char c) {
  switch (c) {
    case 'a':
      return "acts";
    case 'n':
      return "acts, without effect";
    case 'f':
      return "handles a failure";
    case 'w':
      return "waits for others";
    default:
      return "nothing to do";
  }
}

// The action's name in its cell, when the cell is wide enough to be read.
std::string cell_label(const std::string& action, const Geometry& g, int tick, int y,
                       const char* css) {
  const int fits = (g.cell - 6) / 6;
  if (fits < 5) return {};
  std::string name = action.substr(action.find('(') + 1);
  name = name.substr(0, name.find(' '));
  if (static_cast<int>(name.size()) > fits) name = name.substr(0, fits - 1) + "\u2026";
  return fmt::format("<text x=\"{}\" y=\"{}\" class=\"{}\">{}</text>\n", g.x(tick) + 3, y, css,
                     escape(name));
}

std::string timeline_svg(const RunReportInput& input, const RunStory& story,
                         const std::vector<std::string>& lanes) {
  const SimulateResult& r = input.result;
  Geometry g;
  g.ticks = std::max(1, r.ticks);
  for (const auto& [agent, line] : r.timeline)
    g.ticks = std::max(g.ticks, static_cast<int>(line.size()));
  for (const auto& p : r.planned) g.ticks = std::max(g.ticks, p.start + 1);
  g.cell = std::clamp(1000 / g.ticks, 8, 96);
  const int height = g.lane_y(static_cast<int>(lanes.size())) + 10;
  const auto lane_of = [&](const std::string& agent) {
    const auto it = std::find(lanes.begin(), lanes.end(), agent);
    return it == lanes.end() ? -1 : static_cast<int>(it - lanes.begin());
  };

  std::string out = fmt::format(
      "<svg id=\"timeline\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
      "viewBox=\"0 0 {} {}\" role=\"img\" aria-label=\"timeline per agent\">\n"
      "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" "
      "markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" "
      "class=\"arrow-head\"/></marker></defs>\n",
      g.width(), height, g.width(), height);
  // The clock: a label every few ticks.
  const int every = std::max(1, 40 / g.cell);
  out += "<g class=\"axis\">\n";
  for (int t = 0; t < g.ticks; t += every)
    out += fmt::format("<text x=\"{}\" y=\"14\" class=\"tick-label\">{}</text>\n",
                       g.x(t) + g.cell / 2, t);
  out += fmt::format("<text x=\"4\" y=\"14\" class=\"lane-label\">tick</text>\n</g>\n");
  // The world's lane: its events (exogenous changes, what the executors sensed).
  std::map<int, std::vector<std::string>> world_events;
  for (const EventView& e : story.events)
    if (e.agent.empty() || lane_of(e.agent) < 0) world_events[e.tick].push_back(e.text);
  out += "<g class=\"world-lane\">\n<text x=\"4\" y=\"38\" class=\"lane-label\">world</text>\n";
  for (const auto& [tick, texts] : world_events) {
    std::string title = fmt::format("tick {}:", tick);
    for (const std::string& t : texts) title += "\n" + t;
    const int cx = g.x(tick) + g.cell / 2;
    out += fmt::format(
        "<g class=\"world-event\" data-tick=\"{}\" data-count=\"{}\"><title>{}</title>"
        "<path d=\"M{},{} l6,10 l-12,0 z\"/></g>\n",
        tick, texts.size(), escape(title), cx, 25);
  }
  out += "</g>\n";
  // New plans: a line across every lane.
  for (std::size_t k = 0; k < story.plans.size(); ++k) {
    const PlanView& p = story.plans[k];
    const int x = k == 0 ? g.left : g.x(p.tick);
    out += fmt::format(
        "<g class=\"new-plan\" data-tick=\"{}\"><title>{}: {} plan by {}, {} actions, cost "
        "{}</title><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>"
        "<text x=\"{}\" y=\"{}\" class=\"plan-label\">plan {}</text></g>\n",
        p.tick, k == 0 ? "before tick 0" : fmt::format("tick {}", p.tick),
        k == 0 ? "the first" : "a new", escape(p.from), p.actions, p.cost, x, g.top - 6, x,
        height - 6, x + 2, g.top - 8, k + 1);
  }
  // One lane per agent: what it did each tick, and the first plan's schedule under it.
  for (std::size_t lane = 0; lane < lanes.size(); ++lane) {
    const std::string& agent = lanes[lane];
    const int y = g.lane_y(static_cast<int>(lane));
    const auto timeline = r.timeline.find(agent);
    const std::string line = timeline == r.timeline.end() ? std::string() : timeline->second;
    out += fmt::format(
        "<g class=\"lane\" data-agent=\"{}\">\n<text x=\"4\" y=\"{}\" "
        "class=\"lane-label\">{}</text>\n<text x=\"4\" y=\"{}\" class=\"plan-row-label\">"
        "planned</text>\n",
        escape(agent), y + 17, escape(agent), y + 36);
    for (int t = 0; t < static_cast<int>(line.size()); ++t) {
      const char c = line[static_cast<std::size_t>(t)];
      std::string title = fmt::format("tick {}: {} {}", t, agent, cell_words(c));
      if (const auto it = story.acts.find({agent, t}); it != story.acts.end())
        for (const std::string& a : it->second) title += "\n" + a;
      out += fmt::format(
          "<rect class=\"cell {}\" data-tick=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" "
          "height=\"24\"><title>{}</title></rect>\n",
          cell_class(c), t, g.x(t), y + 2, std::max(1, g.cell - 1), escape(title));
      if (const auto it = story.acts.find({agent, t}); it != story.acts.end())
        out += cell_label(it->second.front(), g, t, y + 18, "cell-label");
    }
    for (const auto& p : r.planned) {
      if (p.agent != agent) continue;
      out += fmt::format(
          "<rect class=\"planned\" data-tick=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" "
          "height=\"13\"><title>planned at tick {}: {}</title></rect>\n",
          p.start, g.x(p.start), y + 29, std::max(1, g.cell - 1), p.start, escape(p.action));
      out += cell_label(p.action, g, p.start, y + 39, "planned-label");
    }
    // The executor's troubles (late, malformed, gone, failed) in its lane.
    for (const EventView& e : story.events) {
      if (e.agent != agent) continue;
      const int cx = g.mark_x(e.tick) - (g.cell >= 40 ? 16 : 0);
      out += fmt::format(
          "<g class=\"executor-trouble\" data-tick=\"{}\" data-outcome=\"{}\"><title>tick {}: "
          "{}</title><path d=\"M{},{} l8,8 m0,-8 l-8,8\"/></g>\n",
          e.tick, escape(e.outcome), e.tick, escape(e.text), cx - 4, y + 10);
    }
    out += "</g>\n";
  }
  // Help asked and answered: an arrow from lane to lane at its tick.
  std::map<int, int> help_at_tick;
  for (const HelpView& h : story.help) {
    const int from = lane_of(h.from), to = lane_of(h.to);
    if (from < 0 || to < 0) continue;
    const int shift = (help_at_tick[h.tick]++ % 3) * 4;
    const int x = g.x(h.tick) + g.cell / 2 + (h.request ? -3 : 3) + shift;
    const int y1 = g.lane_y(from) + 14, y2 = g.lane_y(to) + 14;
    out += fmt::format(
        "<g class=\"help {}\" data-tick=\"{}\" data-from=\"{}\" data-to=\"{}\"{}><title>tick "
        "{}: {} {} {}: {}</title><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" "
        "marker-end=\"url(#arrow)\"/></g>\n",
        h.request ? std::string("help-request")
                  : std::string("help-answer ") + verdict_name(h.answer),
        h.tick, escape(h.from), escape(h.to),
        h.request ? "" : fmt::format(" data-answer=\"{}\"", verdict_name(h.answer)), h.tick,
        escape(h.from), h.request ? "asks" : "answers", escape(h.to), escape(h.text), x, y1, x,
        y2 + (y2 > y1 ? -12 : 12));
  }
  // Every failure: a red diamond at its tick in its agent's lane, with who fixed it.
  std::map<std::pair<int, int>, int> stacked;
  for (std::size_t k = 0; k < story.failures.size(); ++k) {
    const FailureView& f = story.failures[k];
    const int lane = lane_of(f.agent);
    if (lane < 0) continue;
    const int cx = g.mark_x(f.tick);
    const int cy = g.lane_y(lane) + 14 - 6 * stacked[{lane, f.tick}]++;
    out += fmt::format(
        "<g class=\"failure\" data-index=\"{}\" data-tick=\"{}\" data-agent=\"{}\" "
        "data-fixed-by=\"{}\"><title>tick {}: {}: {}\nfixed by {}{}{}</title>"
        "<path d=\"M{},{} l8,8 l-8,8 l-8,-8 z\"/><text x=\"{}\" y=\"{}\" "
        "class=\"failure-letter\">{}</text></g>\n",
        k + 1, f.tick, escape(f.agent), fixed_by_name(f.fixed_by), f.tick, escape(f.agent),
        escape(f.what), fixed_by_text(f.fixed_by),
        f.by_whom.empty() ? "" : " (" + escape(f.by_whom) + ")",
        f.reason.empty() ? "" : "\n" + escape(f.reason), cx, cy - 8, cx, cy + 4,
        fixed_by_letter(f.fixed_by));
  }
  return out + "</svg>\n";
}

std::string legend() {
  return "<ul class=\"legend\">"
         "<li><span class=\"swatch act\"></span>acts</li>"
         "<li><span class=\"swatch no-effect\"></span>acts, without effect</li>"
         "<li><span class=\"swatch failure-tick\"></span>handles a failure</li>"
         "<li><span class=\"swatch wait\"></span>waits for others</li>"
         "<li><span class=\"swatch idle\"></span>nothing to do</li>"
         "<li><span class=\"swatch planned\"></span>the first plan's schedule</li>"
         "<li><span class=\"mark failure-mark\">&#9670;</span>a failure: fixed by A (tried again), "
         "T (its T'), O (its online search), H (another agent), R (replanning), X (not fixed)</li>"
         "<li><span class=\"mark help-mark\">&#8595;</span>help asked and answered</li>"
         "<li><span class=\"mark trouble-mark\">&#10005;</span>an executor's trouble</li>"
         "<li><span class=\"mark world-mark\">&#9650;</span>the world changed</li>"
         "</ul>\n";
}

std::string failures_table(const RunStory& story) {
  std::string out =
      "<section><h2>Failures</h2>\n<table id=\"failures\"><tr><th>#</th><th>tick</th>"
      "<th>agent</th><th>what</th><th>fixed by</th><th>by whom</th><th>how</th>"
      "<th>deliberation (s)</th></tr>\n";
  for (std::size_t k = 0; k < story.failures.size(); ++k) {
    const FailureView& f = story.failures[k];
    out += fmt::format(
        "<tr class=\"failure-row\" data-tick=\"{}\" data-agent=\"{}\" data-fixed-by=\"{}\">"
        "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{:.3f}</td></tr>\n",
        f.tick, escape(f.agent), fixed_by_name(f.fixed_by), k + 1, f.tick, escape(f.agent),
        escape(f.what), fixed_by_name(f.fixed_by), escape(f.by_whom), escape(f.reason),
        f.deliberation_s);
  }
  if (story.failures.empty()) out += "<tr><td colspan=\"8\">none</td></tr>\n";
  return out + "</table></section>\n";
}

std::string help_table(const RunStory& story) {
  std::string out =
      "<section><h2>Help between agents</h2>\n<table id=\"help\"><tr><th>tick</th><th>from</th>"
      "<th>to</th><th></th><th>what</th></tr>\n";
  for (const HelpView& h : story.help)
    out += fmt::format(
        "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        h.request ? "help-request-row" : "help-answer-row", h.tick, escape(h.from), escape(h.to),
        h.request ? "asks for" : "answers", escape(h.text));
  if (story.help.empty()) out += "<tr><td colspan=\"5\">none</td></tr>\n";
  return out + "</table></section>\n";
}

std::string events_table(const RunStory& story) {
  std::string out =
      "<section><h2>The world and the executors</h2>\n<table id=\"events\"><tr><th>tick</th>"
      "<th>what</th></tr>\n";
  for (const EventView& e : story.events)
    out += fmt::format("<tr class=\"event-row\"><td>{}</td><td>{}</td></tr>\n", e.tick,
                       escape(e.text));
  if (story.events.empty()) out += "<tr><td colspan=\"2\">none</td></tr>\n";
  return out + "</table></section>\n";
}

constexpr const char* kStyle = R"css(
body { font: 14px/1.4 system-ui, sans-serif; margin: 24px; color: #212121; background: #fff; }
h1 { font-size: 20px; margin: 0 0 4px; } h2 { font-size: 16px; margin: 22px 0 8px; }
.sub { color: #616161; margin: 0 0 12px; }
.figures { display: flex; flex-wrap: wrap; gap: 10px; margin: 0; }
.figure { border: 1px solid #cfd8dc; border-radius: 6px; padding: 6px 12px; min-width: 90px; }
.figure dt { font-size: 12px; color: #607d8b; } .figure dd { margin: 0; font-size: 18px; font-weight: 600; }
.figure[data-key=status] dd[data-value=goal-reached] { color: #2e7d32; }
.figure[data-key=status] dd[data-value=failed] { color: #c62828; }
table { border-collapse: collapse; margin: 8px 0; } td, th { border: 1px solid #cfd8dc; padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #eceff1; font-weight: 600; }
.timeline-box { overflow-x: auto; border: 1px solid #cfd8dc; border-radius: 6px; padding: 6px; }
svg text { font: 12px system-ui, sans-serif; fill: #37474f; }
.lane-label { font-weight: 600; } .plan-row-label { font-size: 10px; fill: #90a4ae; }
.tick-label { text-anchor: middle; font-size: 10px; fill: #78909c; }
.cell.act, .swatch.act { fill: #43a047; background: #43a047; }
.cell.no-effect, .swatch.no-effect { fill: #fb8c00; background: #fb8c00; }
.cell.failure-tick, .swatch.failure-tick { fill: #ef9a9a; background: #ef9a9a; }
.cell.wait, .swatch.wait { fill: #b0bec5; background: #b0bec5; }
.cell.idle, .swatch.idle { fill: #f5f5f5; background: #f5f5f5; }
.planned, .swatch.planned { fill: #90caf9; background: #90caf9; }
.failure path { fill: #d50000; stroke: #fff; stroke-width: 1; }
.failure-letter { fill: #fff !important; font-size: 9px !important; font-weight: 700; text-anchor: middle; }
.help line { stroke: #6a1b9a; stroke-width: 2; } .help-answer line { stroke-dasharray: 3 2; stroke: #8e24aa; }
.help-answer.cannot line, .help-answer.will-not line { stroke: #9e9e9e; }
.arrow-head { fill: #6a1b9a; }
.executor-trouble path { stroke: #000; stroke-width: 2.5; }
.world-event path { fill: #5d4037; }
.new-plan line { stroke: #1565c0; stroke-dasharray: 5 3; } .plan-label { fill: #1565c0; font-size: 10px; }
.legend { list-style: none; padding: 0; display: flex; flex-wrap: wrap; gap: 14px; font-size: 12px; }
.swatch { display: inline-block; width: 14px; height: 12px; margin-right: 4px; vertical-align: middle; border: 1px solid #cfd8dc; }
.mark { margin-right: 4px; font-weight: 700; } .failure-mark { color: #d50000; } .help-mark { color: #6a1b9a; }
.trouble-mark { color: #000; } .world-mark { color: #5d4037; }
.reason { color: #c62828; }
.tables { display: flex; flex-wrap: wrap; gap: 16px; align-items: flex-start; }
.cell-label { fill: #fff !important; font-size: 11px !important; pointer-events: none; }
.planned-label { fill: #0d47a1 !important; font-size: 9px !important; pointer-events: none; }
)css";

}  // namespace

std::string run_report_html(const RunReportInput& input) {
  const RunStory story = read_story(input);
  std::vector<std::string> lanes = input.agents;
  // A failure met by a party with no lane of its own (the one monitor): a lane for it.
  for (const FailureView& f : story.failures)
    if (std::find(lanes.begin(), lanes.end(), f.agent) == lanes.end()) lanes.push_back(f.agent);
  const std::string status = input.result.status();
  std::string out = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src "
      "'unsafe-inline'\">\n<title>{}: {}</title>\n<style>{}</style>\n</head>\n<body>\n"
      "<h1>{} &mdash; {}</h1>\n<p class=\"sub\">{} &middot; {} &middot; {} agents &middot; "
      "parties {}{}</p>\n",
      escape(input.command), escape(status), kStyle, escape(input.command), escape(status),
      escape(input.domain_file), escape(input.problem_file), input.agents.size(),
      escape(input.transport),
      input.executors.empty() ? std::string() : " &middot; executors " + escape(input.executors));
  out += summary_section(input);
  out += "<section><h2>Timeline</h2>\n" + legend() + "<div class=\"timeline-box\">\n" +
         timeline_svg(input, story, lanes) + "</div></section>\n";
  out += failures_table(story);
  out += help_table(story);
  out += events_table(story);
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace mars::reactive
