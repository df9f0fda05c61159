// Outputs decided before the work. A command declares every file it will write (-o, --ipc,
// --events, ...) before it parses or searches, so a mistyped folder costs nothing: add()
// checks each path at once and says why it cannot be written ("is a directory", "no such
// directory", "permission denied"). The contents are staged in temporary files beside their
// targets, and commit() renames them onto the targets together; when the command fails
// first (an error, a limit, a signal), no target is touched; the staged files are removed
// (on SIGINT, SIGTERM and SIGHUP too; after SIGKILL a hidden `.NAME.tmp.*` may remain). If one
// rename fails during commit(), the targets renamed before it get their old content back: all or
// none.
//
//   OutputSet outputs;
//   outputs.add(options.output);               // UsageError (exit 36) when it cannot be written
//   if (!options.ipc.empty()) outputs.add(options.ipc);
//   ... parse, search ...
//   outputs.stage(options.output, plan_json);  // written to a temporary file now
//   outputs.stage(options.ipc, ipc_text);
//   outputs.commit();                          // renamed together; "-" (stdout) printed last
//
// Outputs that are declared but never staged (no plan found) are left as they were. A
// target that exists and is not a regular file (/dev/null, a pipe) is written in place at
// commit(); a symbolic link is followed, so the file it points at is replaced.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mars {

// Throws UsageError naming `path` and the reason when `path` cannot be written now. "-"
// (standard output) always can.
void check_writable(const std::string& path);

class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();  // removes staged files that were not committed

  // Declares an output and checks it (check_writable). The same file twice is a UsageError.
  void add(const std::string& path);
  bool contains(const std::string& path) const;

  // Writes `content` for the declared `path` to its temporary file (kept in memory for "-"
  // and for files written in place). Staging the same path again replaces the content.
  // Throws mars::Error when the disk refuses (full, gone).
  void stage(const std::string& path, std::string_view content);

  // Adds `content` at the end of what is staged for `path` (staged empty first when it was
  // not yet): an output that grows while the command runs (an events log) need not be held
  // in memory. The target is still replaced whole at commit(), or not at all.
  void append(const std::string& path, std::string_view content);

  // Moves every staged file onto its target, then prints what goes to stdout. Throws
  // mars::Error, after restoring the targets already replaced, when a rename fails.
  void commit();

 private:
  struct Output {
    std::string path;       // as given, for messages and lookups
    std::string target;     // where the content goes (symbolic links resolved)
    std::string temp;       // staged temporary file; empty until stage()
    bool in_place = false;  // "-" or an existing non-regular file: written at commit()
    std::string content;    // for in-place outputs
    bool staged = false;
  };
  Output& find(const std::string& path);
  void discard_staged();

  std::vector<Output> outputs_;
  bool committed_ = false;
};

}  // namespace mars
