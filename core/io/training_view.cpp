#include "gts/io/training_view.h"

#include "bop_training_views.h"
#include "gts/io/willow_format.h"

namespace gts {

TrainingViewData readTrainingView(const TrainingView& view) {
  // A BOP view is images plus what its index said; a TUW view is files beside each other.
  return view.depth.empty() ? readWillowTrainingView(view) : bop::readBopTrainingView(view);
}

}  // namespace gts
