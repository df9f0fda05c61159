// The two stored forms of T': the binary T' and ts.json hold the same system and give the
// same answers; a truncated, damaged or empty file is bad input (exit 31), never a crash;
// `mars repair --stream` answers line by line and survives a bad line.
#include <catch2/catch.hpp>
#include <fstream>
#include <random>

#include "core/error.h"
#include "core/file_io.h"
#include "reactive/repair/answer_json.h"
#include "reactive/tprime/binary_sections.h"
#include "reactive/tprime/ts_binary.h"
#include "reactive/tprime/ts_file.h"
#include "tests/reactive/world.h"
#include "tests/support/test_support.h"

using namespace mars;
using namespace mars::reactive;
using nlohmann::json;

namespace {

TransitionSystem mars_ts(const std::string& problem) {
  const auto src = test::source_dir();
  const auto planned = test::plan_pddl(src / "domains/mars/domain.pddl",
                                       src / ("problems/mars/" + problem + ".pddl"));
  REQUIRE(planned);
  ExtendOptions options;
  options.agent = "rover-a";
  return extend(planned->task, planned->plan, options, planned->pddl);
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The answer as mars prints it, timings aside.
json answer(const RepairContext& ctx, std::vector<int> state) {
  RepairQuery query;
  query.observation = observation_of_state(std::move(state));
  query.online_budget = 500;
  return answer_to_json(ctx.ts(), query, repair(ctx, query));
}

}  // namespace

TEST_CASE("binary and JSON T' give the same answers on every state and on perturbed ones",
          "[reactive][ts-forms]") {
  for (const char* problem : {"paper", "p03"}) {
    const TransitionSystem ts = mars_ts(problem);
    test::TempDir dir;
    const auto bin = dir / "ts.mars";
    const auto text = dir / "ts.json";
    write_bytes(bin, ts_to_binary(ts));
    write_bytes(text, ts_to_json(ts).dump());
    REQUIRE(is_ts_binary_file(bin.string()));
    REQUIRE_FALSE(is_ts_binary_file(text.string()));
    const TransitionSystem a = read_ts_file(bin.string());
    const TransitionSystem b = read_ts_file(text.string());
    REQUIRE(a.num_states() == ts.num_states());
    REQUIRE(b.num_states() == ts.num_states());
    CHECK(a.num_transitions() == ts.num_transitions());
    CHECK(b.num_transitions() == ts.num_transitions());
    const RepairContext ca(a), cb(b);
    std::mt19937 rng(31);
    for (int id = 0; id < ts.num_states(); ++id) {
      INFO(problem << " state " << id);
      REQUIRE(a.state(id) == ts.state(id));
      REQUIRE(b.state(id) == ts.state(id));
      CHECK(a.find(ts.state(id)) == id);
      CHECK(answer(ca, a.state(id)) == answer(cb, b.state(id)));
      if (id % 7 != 0) continue;
      std::vector<int> perturbed = ts.state(id);
      const int var = static_cast<int>(rng() % perturbed.size());
      perturbed[var] = static_cast<int>(rng() % ts.task().variables[var].domain_size());
      CHECK(answer(ca, perturbed) == answer(cb, perturbed));
    }
  }
}

TEST_CASE("a damaged binary T' is refused with a message, never read wrong",
          "[reactive][ts-forms]") {
  const TransitionSystem ts = mars_ts("p01");
  const std::string bytes = ts_to_binary(ts);
  test::TempDir dir;
  const auto path = dir / "ts.mars";
  auto refused = [&](const std::string& content) {
    write_bytes(path, content);
    try {
      read_ts_file(path.string());
    } catch (const InputError&) {
      return true;
    }
    return false;
  };
  SECTION("empty, header only, truncated anywhere") {
    CHECK(refused(""));
    CHECK(refused(bytes.substr(0, 8)));
    CHECK(refused(bytes.substr(0, 64)));
    for (std::size_t cut : {bytes.size() / 3, bytes.size() / 2, bytes.size() - 1})
      CHECK(refused(bytes.substr(0, cut)));
  }
  SECTION("a flipped bit is refused, or falls in padding and changes nothing") {
    const RepairContext reference(ts);
    std::mt19937 rng(7);
    int refused_count = 0;
    for (int k = 0; k < 300; ++k) {
      std::string damaged = bytes;
      const std::size_t at = rng() % damaged.size();
      damaged[at] = static_cast<char>(damaged[at] ^ (1 << (rng() % 8)));
      write_bytes(path, damaged);
      // Refused when read, or (a block of a large array) when first used by a query.
      std::vector<json> answers;
      try {
        const TransitionSystem back = read_ts_file(path.string());
        const RepairContext ctx(back);
        for (int id = 0; id < ts.num_states(); id += 5)
          answers.push_back(answer(ctx, back.state(id)));
        back.check_all();  // what other queries would read: every block, the successor generator
        ctx.successors();
      } catch (const InputError&) {
        ++refused_count;
        continue;
      }
      for (int id = 0, k = 0; id < ts.num_states(); id += 5, ++k)
        REQUIRE(answers[k] == answer(reference, ts.state(id)));
    }
    CHECK(refused_count > 250);
  }
  SECTION("the command says why, exit 31") {
    write_bytes(path, bytes.substr(0, bytes.size() / 2));
    const auto out = test::run_mars({"repair", path.string(), "--state", "/dev/null"});
    CHECK(out.exit_code == 31);
    CHECK_THAT(out.err, Catch::Contains("truncated"));
    write_bytes(path, "");
    CHECK(test::run_mars({"repair", path.string(), "--stream"}, "").exit_code == 31);
  }
}

TEST_CASE("a binary T' of another format version is refused, naming both versions",
          "[reactive][ts-forms]") {
  const TransitionSystem ts = mars_ts("paper");
  test::TempDir dir;
  const auto path = dir / "ts.mars";
  // The header as another mars would write it: its version, its checksum (bytes 56-63 over
  // bytes 0-55, docs/ts-format.md).
  auto with_version = [&](std::uint32_t version) {
    std::string bytes = ts_to_binary(ts);
    std::memcpy(bytes.data() + 8, &version, sizeof version);
    const std::uint64_t sum =
        section_checksum(reinterpret_cast<const std::byte*>(bytes.data()), 56);
    std::memcpy(bytes.data() + 56, &sum, sizeof sum);
    return bytes;
  };
  // The one before (an older mars) and the one after (a newer).
  for (std::uint32_t version : {kTsBinaryVersion - 1u, kTsBinaryVersion + 1u}) {
    write_bytes(path, with_version(version));
    try {
      read_ts_file(path.string());
      FAIL("version " << version << " was read");
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains(fmt::format("format version {}", version)) &&
                               Catch::Contains(fmt::format("reads version {}", kTsBinaryVersion)) &&
                               Catch::Contains("extend the plan again"));
    }
  }
  write_bytes(path, with_version(1));
  const auto out = test::run_mars({"repair", path.string(), "--state", "/dev/null"});
  CHECK(out.exit_code == 31);
  CHECK_THAT(out.err, Catch::Contains("older mars"));
}

TEST_CASE("a flipped bit in any section mars reads is refused before it is used",
          "[reactive][ts-forms]") {
  const TransitionSystem ts = mars_ts("p03");
  const std::string bytes = ts_to_binary(ts);
  test::TempDir dir;
  const auto path = dir / "ts.mars";
  write_bytes(path, bytes);
  const std::vector<SectionReader::Place> places =
      SectionReader(path.string(), kTsBinaryVersion).places();
  CHECK(places.size() > 40);
  int damaged = 0;
  for (const SectionReader::Place& place : places) {
    // "meta" is for people and tools (options, figures): mars never reads it.
    if (place.name == "meta" || place.bytes == 0) continue;
    INFO("section " << place.name);
    std::string copy = bytes;
    copy[place.offset + place.bytes / 2] ^= 0x10;
    write_bytes(path, copy);
    bool refused = false;
    try {
      const TransitionSystem back = read_ts_file(path.string());
      const RepairContext ctx(back);
      for (int id = 0; id < back.num_states(); ++id) answer(ctx, back.state(id));
      back.check_all();  // every block of T''s own arrays
      ctx.successors();  // the stored successor generator
    } catch (const InputError& e) {
      refused = true;
      CHECK_THAT(e.what(), Catch::Contains("ts.mars"));
    }
    CHECK(refused);
    ++damaged;
  }
  CHECK(damaged > 30);
}

TEST_CASE("a damaged block of T' is refused when a query first reads it, exit 31",
          "[reactive][ts-forms]") {
  const TransitionSystem ts = mars_ts("paper");
  const std::string bytes = ts_to_binary(ts);
  test::TempDir dir;
  const auto path = dir / "ts.mars";
  write_bytes(path, bytes);
  SectionReader::Place cost{};
  for (const auto& p : SectionReader(path.string(), kTsBinaryVersion).places())
    if (p.name == "cost_to_go") cost = p;
  REQUIRE(cost.by_blocks);
  std::string damaged = bytes;
  damaged[cost.offset + 3] ^= 0x01;
  write_bytes(path, damaged);
  const TransitionSystem back = read_ts_file(path.string());  // not read at load
  const RepairContext ctx(back);
  try {
    answer(ctx, back.state(back.plan_state_ids[0]));
    FAIL("a damaged cost_to_go was used");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("section 'cost_to_go'") && Catch::Contains("checksum"));
  }
  const json state{{"facts", test::fluent_atoms(ts.task(), ts.state(ts.plan_state_ids[0]))}};
  write_bytes(dir / "s.json", state.dump());
  const auto out = test::run_mars({"repair", path.string(), "--state", (dir / "s.json").string()});
  CHECK(out.exit_code == 31);
  CHECK_THAT(out.err, Catch::Contains("section 'cost_to_go'"));
  CHECK(out.out.empty());
}

TEST_CASE("mars repair --stream answers every line and survives a bad one",
          "[reactive][ts-forms]") {
  const TransitionSystem ts = mars_ts("paper");
  test::TempDir dir;
  const auto path = dir / "ts.mars";
  write_bytes(path, ts_to_binary(ts));
  std::string input;
  std::vector<std::string> expected;
  for (int id = 0; id < ts.num_states(); ++id) {
    if (id == 2) input += "{\"facts\": [\"(at rover-a\"]}\n";  // malformed atom
    if (id == 4) input += "not json at all\n";
    input += json{{"facts", test::fluent_atoms(ts.task(), ts.state(id))}}.dump() + "\n";
  }
  input += "{\"facts\": " + json(test::fluent_atoms(ts.task(), ts.state(0))).dump() +
           ", \"failed_step\": 1}\n";
  const auto out = test::run_mars({"repair", path.string(), "--stream"}, input);
  REQUIRE(out.exit_code == 0);
  std::vector<json> answers;
  std::istringstream lines(out.out);
  for (std::string line; std::getline(lines, line);) answers.push_back(json::parse(line));
  REQUIRE(answers.size() == static_cast<std::size_t>(ts.num_states()) + 3);
  CHECK(answers[2]["status"] == "error");
  CHECK(answers[2]["exit_code"] == 31);
  CHECK(answers[2]["line"] == 3);
  CHECK(answers[5]["status"] == "error");
  int ok = 0;
  for (const json& a : answers) ok += a["status"] != "error" ? 1 : 0;
  CHECK(ok == ts.num_states() + 1);
  // The per-line failed step applies to that line only.
  CHECK(answers.back()["status"] == "repaired");
  CHECK(answers.back()["recovery"][0] != "(navigate rover-a w2 w1)");
}
