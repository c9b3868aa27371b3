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

// Whole file as bytes; throws std::runtime_error naming the file when it cannot be read.
std::string readFileBytes(const std::filesystem::path& path);

}  // namespace plantrec
