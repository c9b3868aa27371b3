// Reading the JSON files of a reconstruction folder (report/ only).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

namespace plantrec {

// The file parsed; throws InputError naming it when it is missing or not JSON.
nlohmann::json readJsonFile(const std::filesystem::path& path);

}  // namespace plantrec
