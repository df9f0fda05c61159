// Catch2's main, compiled once for all test executables. A test that cannot run here (the
// benchmark PDDL is absent, a permission test under root) says so with a WARN whose text
// contains "skipped"; when nothing failed, the process then exits with kSkipExitCode, which
// CTest reports as "Skipped" (SKIP_RETURN_CODE in tests/CMakeLists.txt), not as passed.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

namespace {

constexpr int kSkipExitCode = 77;  // the Automake convention, also tests/CMakeLists.txt
bool g_skipped = false;

struct SkipListener : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  bool assertionEnded(const Catch::AssertionStats& stats) override {
    const Catch::AssertionResult& result = stats.assertionResult;
    if (result.getResultType() == Catch::ResultWas::Warning &&
        result.getMessage().find("skipped") != std::string::npos)
      g_skipped = true;
    return true;
  }
};

}  // namespace

CATCH_REGISTER_LISTENER(SkipListener)

int main(int argc, char* argv[]) {
  const int failures = Catch::Session().run(argc, argv);
  if (failures == 0 && g_skipped) return kSkipExitCode;
  // Catch returns the number of failed assertions: 77 of them must not read as "skipped".
  return failures == kSkipExitCode ? kSkipExitCode + 1 : failures;
}
