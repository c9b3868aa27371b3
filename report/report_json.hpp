// Reading the JSON files of a reconstruction folder (report/ only).
#pragma once

#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>

namespace plantrec {

// The file parsed; throws InputError naming it when it is missing or not JSON.
nlohmann::json readJsonFile(const std::filesystem::path& path);

// j[key] when j is an object that has it, else an empty object (so that .value() and member()
// chain through a report that lacks a section).
const nlohmann::json& member(const nlohmann::json& j, const char* key);
// The number at j[path[0]][path[1]]..., NaN where any step is missing or it is not a number.
double numberAt(const nlohmann::json& j, std::initializer_list<const char*> path);
// A reconstruction's report.json: its views less its unregistered_views.
int registeredViewCount(const nlohmann::json& report);

}  // namespace plantrec
