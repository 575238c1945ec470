#pragma once
#include <filesystem>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/io/dataset_writer.h"

namespace gts {

// Writes every part of `source` (models, training views, test views with ground truth) to `out`
// in `format`, one view at a time.
void convertDataset(const Dataset& source, DatasetFormat format, const std::filesystem::path& out,
                    const WriterOptions& options, ProgressSink& progress);

}  // namespace gts
