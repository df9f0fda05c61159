#include "core/output_set.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "tests/support/test_support.h"

using namespace mars;
namespace fs = std::filesystem;

namespace {

// The names in `dir`, to see that no temporary file is left behind.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

std::string usage_error_of(const std::string& path) {
  try {
    OutputSet outputs;
    outputs.add(path);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("an output path is refused before the work, saying why", "[core][outputs]") {
  test::TempDir dir;
  CHECK(usage_error_of(dir.path().string()) ==
        fmt::format("cannot write '{}': is a directory", dir.path().string()));
  const std::string missing = (dir / "no-such-folder" / "plan.json").string();
  CHECK(usage_error_of(missing) == fmt::format("cannot write '{}': no such directory '{}'", missing,
                                               (dir / "no-such-folder").string()));
  test::write_text(dir / "file", "x");
  const std::string under_file = (dir / "file" / "plan.json").string();
  CHECK(usage_error_of(under_file) == fmt::format("cannot write '{}': '{}' is not a directory",
                                                  under_file, (dir / "file").string()));
  CHECK(usage_error_of("") == "an output file name is empty");
  CHECK(names_in(dir.path()) == std::vector<std::string>{"file"});  // the probe left nothing
}

TEST_CASE("a folder without write permission is refused", "[core][outputs]") {
  if (geteuid() == 0) {
    WARN("skipped: running as root, permissions do not stop root");
    return;
  }
  test::TempDir dir;
  fs::create_directory(dir / "ro");
  fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const std::string path = (dir / "ro" / "plan.json").string();
  CHECK(usage_error_of(path) == fmt::format("cannot write '{}': permission denied", path));
  fs::permissions(dir / "ro", fs::perms::owner_all);
}

TEST_CASE("the same file given for two outputs is refused", "[core][outputs]") {
  test::TempDir dir;
  OutputSet outputs;
  outputs.add((dir / "a.json").string());
  CHECK_THROWS_AS(outputs.add((dir / "a.json").string()), UsageError);
  CHECK_THROWS_AS(outputs.add((dir / "." / "a.json").string()), UsageError);
  outputs.add("-");
  CHECK_THROWS_AS(outputs.add("-"), UsageError);
}

TEST_CASE("staged outputs appear together at commit", "[core][outputs]") {
  test::TempDir dir;
  test::write_text(dir / "a.json", "old a");
  {
    OutputSet outputs;
    outputs.add((dir / "a.json").string());
    outputs.add((dir / "b.txt").string());
    outputs.stage((dir / "a.json").string(), "new a");
    outputs.stage((dir / "b.txt").string(), "new b");
    // Before commit: the old content, and the new one only in temporary files.
    CHECK(test::read_text(dir / "a.json") == "old a");
    CHECK_FALSE(fs::exists(dir / "b.txt"));
    outputs.commit();
  }
  CHECK(test::read_text(dir / "a.json") == "new a");
  CHECK(test::read_text(dir / "b.txt") == "new b");
  CHECK(names_in(dir.path()) == std::vector<std::string>{"a.json", "b.txt"});
}

TEST_CASE("a command that fails before commit leaves every target as it was", "[core][outputs]") {
  test::TempDir dir;
  test::write_text(dir / "a.json", "old a");
  try {
    OutputSet outputs;
    outputs.add((dir / "a.json").string());
    outputs.add((dir / "b.txt").string());
    outputs.stage((dir / "a.json").string(), "new a");
    throw InputError::in_file("x", "the work failed");
  } catch (const InputError&) {
  }
  CHECK(test::read_text(dir / "a.json") == "old a");
  CHECK(names_in(dir.path()) == std::vector<std::string>{"a.json"});
}

TEST_CASE("a rename failing half-way puts the replaced targets back", "[core][outputs]") {
  test::TempDir dir;
  test::write_text(dir / "a.json", "old a");
  OutputSet outputs;
  outputs.add((dir / "a.json").string());
  outputs.add((dir / "b.txt").string());  // absent at first
  outputs.add((dir / "c.txt").string());
  outputs.stage((dir / "a.json").string(), "new a");
  outputs.stage((dir / "b.txt").string(), "new b");
  outputs.stage((dir / "c.txt").string(), "new c");
  // Something takes c.txt's place during the work: a folder that is not empty.
  fs::create_directories(dir / "c.txt" / "inside");
  CHECK_THROWS_AS(outputs.commit(), Error);
  CHECK(test::read_text(dir / "a.json") == "old a");
  CHECK_FALSE(fs::exists(dir / "b.txt"));
  CHECK(fs::is_directory(dir / "c.txt" / "inside"));
}

TEST_CASE("an output declared but never staged is not touched", "[core][outputs]") {
  test::TempDir dir;
  test::write_text(dir / "a.json", "old a");
  OutputSet outputs;
  outputs.add((dir / "a.json").string());
  outputs.add((dir / "b.txt").string());
  outputs.stage((dir / "b.txt").string(), "b");
  outputs.commit();
  CHECK(test::read_text(dir / "a.json") == "old a");
  CHECK(test::read_text(dir / "b.txt") == "b");
  CHECK_THROWS_AS(outputs.stage((dir / "c.txt").string(), "c"), InternalError);
}

TEST_CASE("a device is written in place and a symbolic link is followed", "[core][outputs]") {
  test::TempDir dir;
  {
    OutputSet outputs;
    outputs.add("/dev/null");
    outputs.stage("/dev/null", "nothing");
    outputs.commit();
  }
  struct stat st {};
  REQUIRE(stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));

  test::write_text(dir / "real.json", "old");
  fs::create_symlink(dir / "real.json", dir / "link.json");
  OutputSet outputs;
  outputs.add((dir / "link.json").string());
  CHECK_THROWS_AS(outputs.add((dir / "real.json").string()), UsageError);  // the same file
  outputs.stage((dir / "link.json").string(), "new");
  outputs.commit();
  CHECK(fs::is_symlink(dir / "link.json"));
  CHECK(test::read_text(dir / "real.json") == "new");
}
