#pragma once
// The detector's parameters as a JSON document (`gtstudio-cli detect --params P.json`): any
// subset of the defaults (the paper's values) may be given, grouped as they are in
// DetectorParams; a key the detector does not know is an error, so a misspelt parameter never
// silently keeps its default.
//
//   {"features": {"stride": 20, "min_features": 150, "min_stride": 4},
//    "segment": {"plane_threshold": 0.012, ...}, "pose": {"eps3d": 0.01, ...},
//    "rules": {"r_nn": 1.5, "r_color": 0.3, "blend_threshold": 0.2, ...}, "verify_top": 5,
//    "blending": "blending+mf"}
#include <filesystem>
#include <string>

#include "gts/detect/detector.h"

namespace gts::detect {

// Parameters with the overrides of `text` (a JSON object) applied to `base`. Throws gts::Error
// naming `source` and the offending key for malformed JSON, unknown keys or values of the wrong
// type or range.
DetectorParams parseDetectorParams(const std::string& text, const std::filesystem::path& source,
                                   DetectorParams base = {});
DetectorParams readDetectorParams(const std::filesystem::path& file, DetectorParams base = {});
// The parameters a stored run (its breakdown's "params") was detected with, for deciding its
// clusters again. A run lists every parameter it had, so one it lacks did not exist then and
// is taken as off where it changes a decision or the candidates (rules.lead_over_ratio: 5,
// never; resting_fit.enabled: 0).
DetectorParams storedRunParams(const std::string& text, const std::filesystem::path& source);

// Every parameter, as the document parseDetectorParams reads (for the results' JSON and docs).
std::string detectorParamsJson(const DetectorParams& params);

}  // namespace gts::detect
