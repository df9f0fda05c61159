// The picture of a run (`--report run.html`) as a person sees it: rendered by headless
// Chromium (Debian's `chromium`) from the file alone, with no server and no network, it has
// one lane per agent, every failure marked where and by whom it was fixed, the help between
// agents, and the summary's numbers; the screenshot shows the lanes' colours and the
// failures' marks. Skipped with a message where Chromium is not installed.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <regex>

#include "tests/support/test_support.h"

using namespace mars;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kDomain = (test::source_dir() / "domains/mars/domain.pddl").string();
const std::string kTeam = (test::source_dir() / "problems/mars/team.pddl").string();
const std::string kScenario = (test::source_dir() / "problems/mars/team-scenario.json").string();

std::optional<std::string> chromium() {
  for (const char* name : {"chromium", "chromium-browser"})
    if (std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0)
      return std::string(name);
  return std::nullopt;
}

#define SKIP_WITHOUT_CHROMIUM()                                                     \
  const auto browser = chromium();                                                  \
  if (!browser) {                                                                   \
    WARN("skipped: headless Chromium is not installed (apt-get install chromium)"); \
    return;                                                                         \
  }

// Runs headless Chromium on `page` with `what` (--dump-dom, --screenshot=FILE); its stdout.
std::string render(const std::string& browser, const fs::path& page, const std::string& what,
                   const test::TempDir& dir) {
  const fs::path out = dir / "chromium.out", profile = dir / "profile";
  const std::string command =
      "timeout 120 " + browser +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --hide-scrollbars --window-size=1300,1000 --user-data-dir='" +
      profile.string() + "' " + what + " 'file://" + page.string() + "' > '" + out.string() +
      "' 2>/dev/null";
  REQUIRE(std::system(command.c_str()) == 0);
  return test::read_text(out);
}

int count(const std::string& text, const std::regex& pattern) {
  return static_cast<int>(std::distance(std::sregex_iterator(text.begin(), text.end(), pattern),
                                        std::sregex_iterator()));
}

// The opening tags in `dom` of the elements with class `css` (first in their class list).
std::vector<std::string> tags_of(const std::string& dom, const std::string& element,
                                 const std::string& css) {
  const std::regex tag("<" + element + " class=\"" + css + "[ \"][^>]*>");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), tag); it != std::sregex_iterator();
       ++it)
    out.push_back(it->str());
  return out;
}

std::string attribute(const std::string& tag, const std::string& name) {
  std::smatch m;
  const std::regex pattern(" " + name + "=\"([^\"]*)\"");
  return std::regex_search(tag, m, pattern) ? m[1].str() : std::string();
}

// How many pixels of each colour (#rrggbb) the PNG has, counted by a Python helper (the
// standard library's zlib is all it takes to read a PNG).
json pixel_counts(const fs::path& png, const std::vector<std::string>& colours) {
  std::string command = "python3 '" +
                        (test::source_dir() / "tests/support/png_colours.py").string() + "' '" +
                        png.string() + "'";
  for (const std::string& c : colours) command += " '" + c + "'";
  const fs::path out = png.string() + ".json";
  REQUIRE(std::system((command + " > '" + out.string() + "'").c_str()) == 0);
  return json::parse(test::read_text(out));
}

// What a person would look for in the report of a run whose summary is `summary`.
void check_report(const std::string& browser, const fs::path& report, const json& summary,
                  const std::vector<std::string>& agents, const test::TempDir& dir) {
  const std::string dom = render(browser, report, "--dump-dom", dir);
  // One lane per agent, in the team's order.
  const auto lanes = tags_of(dom, "g", "lane");
  REQUIRE(lanes.size() == agents.size());
  for (std::size_t k = 0; k < agents.size(); ++k)
    CHECK(attribute(lanes[k], "data-agent") == agents[k]);
  // Every failure marked in its agent's lane at its tick, with who fixed it.
  const auto marks = tags_of(dom, "g", "failure");
  REQUIRE(marks.size() == summary["failure_list"].size());
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const json& f = summary["failure_list"][k];
    CHECK(attribute(marks[k], "data-agent") == f["agent"].get<std::string>());
    CHECK(attribute(marks[k], "data-tick") == std::to_string(f["tick"].get<int>()));
    CHECK(attribute(marks[k], "data-fixed-by") == f["fixed_by"].get<std::string>());
  }
  CHECK(tags_of(dom, "tr", "failure-row").size() == marks.size());
  // The summary's numbers.
  for (const char* key :
       {"ticks", "failures", "makespan", "plans_made", "executed_cost", "plan_cost"}) {
    INFO(key);
    const std::regex figure("data-key=\"" + std::string(key) +
                            "\"><dt>[^<]*</dt><dd data-value=\"" + summary[key].dump() + "\">");
    CHECK(count(dom, figure) == 1);
  }
  CHECK(count(dom, std::regex("data-value=\"" + summary["status"].get<std::string>() + "\"")) == 1);
  // Each agent's line of ticks: as many cells as ticks, of the kind the summary says.
  for (const std::string& agent : agents) {
    INFO(agent);
    const std::string line = summary["per_agent"][agent]["timeline"];
    const std::string lane = dom.substr(dom.find("<g class=\"lane\" data-agent=\"" + agent + "\""));
    const std::string cells = lane.substr(0, lane.find("</g>"));
    CHECK(count(cells, std::regex("<rect class=\"cell ")) == static_cast<int>(line.size()));
    CHECK(count(cells, std::regex("<rect class=\"cell act\"")) ==
          std::count(line.begin(), line.end(), 'a'));
  }
  // The planned schedule is drawn under what happened.
  CHECK(tags_of(dom, "rect", "planned").size() >= 1);

  const fs::path png = dir / "report.png";
  render(browser, report, "--screenshot='" + png.string() + "'", dir);
  REQUIRE(fs::exists(png));
  // The lanes' colours and the red of the failures' marks are on the screen: more of each
  // than the legend's swatch (14 x 12 pixels) has, about what the cells drawn cover (each
  // at least 7 x 24 pixels, a diamond about 100).
  int acts = 0, handled = 0;
  for (const std::string& agent : agents) {
    const std::string line = summary["per_agent"][agent]["timeline"];
    acts += static_cast<int>(std::count(line.begin(), line.end(), 'a'));
    handled += static_cast<int>(std::count(line.begin(), line.end(), 'f'));
  }
  const int swatch = 14 * 12;
  const json pixels = pixel_counts(png, {"#43a047", "#90caf9", "#d50000", "#ef9a9a"});
  INFO(pixels.dump());
  CHECK(pixels["#43a047"].get<int>() > swatch + acts * 7 * 24 * 3 / 4);
  CHECK(pixels["#90caf9"].get<int>() > swatch + 7 * 13 * 3 / 4);  // the plan's schedule
  CHECK(pixels["#d50000"].get<int>() >= 40 * static_cast<int>(marks.size()));
  if (handled > 0) CHECK(pixels["#ef9a9a"].get<int>() > swatch + handled * 7 * 24 / 2);
}

}  // namespace

TEST_CASE("report: simulate's picture of the team scenario, in headless Chromium", "[report]") {
  SKIP_WITHOUT_CHROMIUM();
  test::TempDir dir;
  const fs::path report = dir / "run.html";
  const auto r =
      test::run_mars({"-q", "simulate", kDomain, kTeam, "--agents=rover-a,rover-b,lander-l",
                      "--scenario", kScenario, "--report", report.string()});
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  REQUIRE(summary["failures"] == 4);
  check_report(*browser, report, summary, {"rover-a", "rover-b", "lander-l"}, dir);
  // Rover A asked the lander for help, and the lander answered: an arrow each way.
  const std::string dom = render(*browser, report, "--dump-dom", dir);
  const auto requests = tags_of(dom, "g", "help");
  REQUIRE(requests.size() == 2);
  CHECK(attribute(requests[0], "data-from") == "rover-a");
  CHECK(attribute(requests[0], "data-to") == "lander-l");
  CHECK(attribute(requests[1], "data-answer") == "can-help");
  // How each failure was fixed and by whom, in words.
  CHECK(dom.find("lander-l</td>") != std::string::npos);  // the helper of the third
  CHECK(dom.find("rover-a's planning agent") != std::string::npos);
}

TEST_CASE("report: mars run's picture with the Python executors, in headless Chromium",
          "[report]") {
  SKIP_WITHOUT_CHROMIUM();
  test::TempDir dir;
  const fs::path report = dir / "run.html";
  const auto r = test::run_mars_within(
      {"-q", "run", kDomain, kTeam, "--agents=rover-a,rover-b,lander-l", "--report",
       report.string(), "--executor-cmd",
       "python3 '" + (test::source_dir() / "examples/executor/mars_executor.py").string() +
           "' --agent {agent} --scenario '" + kScenario + "'"},
      std::chrono::seconds(240));
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  check_report(*browser, report, summary, {"rover-a", "rover-b", "lander-l"}, dir);
  // The executor's outcome "no effect" of rover A's first move is marked in its lane.
  const std::string dom = render(*browser, report, "--dump-dom", dir);
  const auto troubles = tags_of(dom, "g", "executor-trouble");
  REQUIRE(troubles.size() == 1);
  CHECK(attribute(troubles[0], "data-outcome") == "no-effect");
  CHECK(attribute(troubles[0], "data-tick") == "0");
}

TEST_CASE("report: one file that needs nothing else, written only when the run was made",
          "[report]") {
  test::TempDir dir;
  const fs::path report = dir / "run.html";
  const auto r =
      test::run_mars({"-q", "simulate", kDomain, kTeam, "--agents=rover-a,rover-b,lander-l",
                      "--scenario", kScenario, "--report", report.string()});
  REQUIRE(r.exit_code == 0);
  const std::string html = test::read_text(report);
  // Nothing to fetch: no script, no link, no image or frame source, and a content security
  // policy that would refuse any.
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find(" src=") == std::string::npos);
  CHECK(count(html, std::regex("https?://")) ==
        count(html, std::regex("http://www.w3.org/2000/svg")));
  CHECK(html.find("default-src 'none'") != std::string::npos);
  // A report that cannot be written is refused before the run, and nothing is left.
  const auto bad = test::run_mars(
      {"-q", "simulate", kDomain, kTeam, "--report", (dir / "no-such-dir" / "run.html").string()});
  CHECK(bad.exit_code == 36);
  CHECK_FALSE(fs::exists(dir / "no-such-dir"));
}
