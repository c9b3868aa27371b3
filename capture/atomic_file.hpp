// Outputs are written to a temporary name beside the target and renamed when complete, so an
// interrupted run never leaves a half-written file under the final name.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace plantrec {

// Calls `write` with a stream on "<path>.tmp-<pid>", then renames it to `path`. Creates the
// parent folder. Throws std::runtime_error naming the file when anything fails.
void writeFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& write);

void writeFileAtomic(const std::filesystem::path& path, const std::string& bytes);

// An output folder written as a whole: files go into "<target>.partial-<pid>" beside it, and
// commit() puts that folder in the target's place in one step (renameat2 RENAME_EXCHANGE when
// the target exists, so a reader sees the old folder or the new one, never a mix; nothing of
// the earlier run survives). Destroyed without commit (an error), the staging folder goes.
// A target that exists, is not empty and lacks `marker` (a file this kind of run writes, such
// as report.json) is refused: a run never replaces a folder it did not write.
class OutputFolder {
 public:
  OutputFolder(std::filesystem::path target, std::string marker);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  const std::filesystem::path& path() const { return staging_; }  // write here
  const std::filesystem::path& target() const { return target_; }
  void commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

// Temporary outputs (staging folders, "*.tmp-<pid>" files) are removed when the process gets
// SIGINT or SIGTERM; the handler is installed on first use (fork + exec of rm: signal-safe).
void removeOnSignal(const std::filesystem::path& path);
void keepOnSignal(const std::filesystem::path& path);

// Whole file as bytes; throws std::runtime_error naming the file when it cannot be read.
std::string readFileBytes(const std::filesystem::path& path);

}  // namespace plantrec
