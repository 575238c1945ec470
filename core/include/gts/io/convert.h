#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/io/dataset_writer.h"

namespace gts {

// Writes every part of `source` (models, training views, test views with ground truth) to `out`
// in `format`, one view at a time, into a StagedFolder renamed to `out` when complete
// (`options.force` replaces a non-empty `out` then, and only then). Returns notes for the user
// (working folders of killed runs cleaned up).
std::vector<std::string> convertDataset(const Dataset& source, DatasetFormat format,
                                        const std::filesystem::path& out,
                                        const WriterOptions& options, ProgressSink& progress);

// The parts convertDataset writes before the test views, for other streaming writers (the export
// of corrected ground truth): every object's mesh and model cloud, and its training views.
// `step` is called with a stage text before each of the modelPartCount() parts (it may throw
// gts::Cancelled).
std::size_t modelPartCount(const Dataset& source);
void writeModels(const Dataset& source, DatasetWriter& writer,
                 const std::function<void(const std::string& stage)>& step);

// Throws gts::Error naming `out` when it is the source folder, lies inside it or contains it: a
// forced run replaces its output, which would destroy the source.
void refuseOverlap(const std::filesystem::path& sourceRoot, const std::filesystem::path& out);

}  // namespace gts
