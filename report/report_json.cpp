#include "report/report_json.hpp"

#include "capture/atomic_file.hpp"
#include "capture/input_error.hpp"

namespace plantrec {

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  try {
    return nlohmann::json::parse(readFileBytes(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

}  // namespace plantrec
