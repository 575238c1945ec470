#pragma once
// The "corrections" section of a project file (project.cpp writes the rest). Private to
// gts_annotate, so that nlohmann/json stays out of the public headers.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gts/annotate/corrections.h"

namespace gts::detail {

nlohmann::json correctionsToJson(const Corrections& corrections);
// Throws gts::Error naming `file` and the entry that is wrong.
Corrections correctionsFromJson(const nlohmann::json& j, const std::filesystem::path& file);

}  // namespace gts::detail
