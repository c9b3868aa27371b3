#include "capture/atomic_file.hpp"
#include "capture/input_error.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace plantrec {
namespace {

// Paths to remove on SIGINT/SIGTERM, as fixed C strings the handler can read without locks or
// allocation (a slot is live while its first byte is not 0).
constexpr size_t kSlots = 64, kPathMax = 4096;
std::array<std::array<char, kPathMax>, kSlots> g_paths{};
std::mutex g_paths_mutex;
std::once_flag g_handler_once;

void removePendingAndExit(int sig) {
  for (auto& slot : g_paths) {
    if (slot[0] == 0) continue;
    const pid_t pid = fork();  // fork, execve and waitpid are async-signal-safe
    if (pid == 0) {
      char* const argv[] = {const_cast<char*>("rm"), const_cast<char*>("-rf"), const_cast<char*>("--"), slot.data(), nullptr};
      char* const envp[] = {nullptr};
      execve("/bin/rm", argv, envp);
      _exit(127);
    }
    if (pid > 0) waitpid(pid, nullptr, 0);
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

void installHandler() {
  struct sigaction sa {};
  sa.sa_handler = removePendingAndExit;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

void removeOnSignal(const std::filesystem::path& path) {
  std::call_once(g_handler_once, installHandler);
  const std::string p = std::filesystem::absolute(path).string();
  if (p.size() + 1 > kPathMax) return;
  std::lock_guard<std::mutex> lock(g_paths_mutex);
  for (auto& slot : g_paths)
    if (slot[0] == 0) {
      std::memcpy(slot.data() + 1, p.c_str() + 1, p.size());  // the first byte last: live when complete
      slot[0] = p[0];
      return;
    }
}

void keepOnSignal(const std::filesystem::path& path) {
  const std::string p = std::filesystem::absolute(path).string();
  std::lock_guard<std::mutex> lock(g_paths_mutex);
  for (auto& slot : g_paths)
    if (slot[0] != 0 && p == slot.data()) slot[0] = 0;
}

OutputFolder::OutputFolder(std::filesystem::path target, std::string marker) : target_(std::move(target)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    if (!fs::is_directory(target_, ec)) throw InputError(target_.string() + ": exists and is not a folder");
    if (!fs::is_empty(target_, ec) && !fs::exists(target_ / marker, ec))
      throw InputError(target_.string() + ": exists and holds no " + marker +
                               " (not an output of this command): choose another output folder, or empty it");
  }
  fs::path t = target_;
  if (t.filename().empty()) t = t.parent_path();  // "out/"
  staging_ = t.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(staging_, ec);
  removeOnSignal(staging_);
  if (!fs::create_directories(staging_, ec) && ec)
    throw std::runtime_error(staging_.string() + ": cannot create the output folder: " + ec.message());
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
  keepOnSignal(staging_);
}

void OutputFolder::commit() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
      const std::string why = std::strerror(errno);
      throw std::runtime_error(target_.string() + ": cannot replace the output folder: " + why);
    }
    fs::remove_all(staging_, ec);  // now the earlier run's folder
  } else {
    fs::rename(staging_, target_, ec);
    if (ec) throw std::runtime_error(target_.string() + ": cannot create the output folder: " + ec.message());
  }
  committed_ = true;
  keepOnSignal(staging_);
}

void writeFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  removeOnSignal(tmp);
  struct Unregister {
    const fs::path& p;
    ~Unregister() { keepOnSignal(p); }
  } unregister{tmp};
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
    try {
      write(out);
    } catch (...) {
      out.close();
      fs::remove(tmp, ec);
      throw;
    }
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw std::runtime_error(path.string() + ": write failed (disk full?)");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();  // before remove() overwrites ec
    fs::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot rename temporary file: " + why);
  }
}

void writeFileAtomic(const std::filesystem::path& path, const std::string& bytes) {
  writeFileAtomic(path, [&](std::ostream& out) { out.write(bytes.data(), bytes.size()); });
}

std::string readFileBytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string() + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path.string() + ": cannot open (missing or unreadable)");
  // One read of the size the file says it has (a stream into a string copied a 60 MB mesh.ply
  // three times: a third of `plantrec traits` on it), else, for pipes, whatever comes.
  const std::streamoff size = in.tellg();
  if (size <= 0) {
    in.clear();
    in.seekg(0);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::string bytes(size_t(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw InputError(path.string() + ": cannot read (" + std::to_string(in.gcount()) + " of " +
                                                     std::to_string(size) + " bytes)");
  return bytes;
}

}  // namespace plantrec
