// A measured plant written for scripts and viewers: traits.json (SI units, z up, heights above
// the soil reference; keys documented in docs/outputs.md) and organs.ply (the measured points,
// a colour per organ and per leaf, for CloudCompare or MeshLab).
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "traits/plant_measurement.hpp"

namespace plantrec {

nlohmann::json traitsJson(const PlantMeasurement& m, const std::string& source);
void writeTraitsJson(const std::filesystem::path& path, const PlantMeasurement& m, const std::string& source);

// The organ colours: pot brown, stem yellow, other grey, each leaf a hue of its own.
void writeOrgansPly(const std::filesystem::path& path, const PointCloud& cloud, const OrganLabels& organs);

}  // namespace plantrec
