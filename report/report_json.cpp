#include "report/report_json.hpp"

#include <cmath>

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

const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  return j.is_object() && j.contains(key) ? j[key] : kEmpty;
}

double numberAt(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return NAN;
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : NAN;
}

int registeredViewCount(const nlohmann::json& report) {
  return member(report, "views").is_number() ? report["views"].get<int>() - int(report.value("unregistered_views", nlohmann::json::array()).size())
                                             : 0;
}

}  // namespace plantrec
