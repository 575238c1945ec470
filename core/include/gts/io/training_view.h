#pragma once
// Reading one training view of an object, whatever layout it comes from (TUW files or BOP
// images with their JSON index), for training and conversion.
#include "gts/dataset/types.h"
#include "gts/io/dataset_writer.h"

namespace gts {

// Colour, organized cloud, the object's pixels, the camera and the pose (camera -> object).
// Throws gts::Error naming the bad file.
TrainingViewData readTrainingView(const TrainingView& view);

}  // namespace gts
