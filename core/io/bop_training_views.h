#pragma once
// BOP training views (private to core/io): the images of a train*/ split, one training view per
// object instance annotated in them, attached to the dataset's objects at open.
#include <filesystem>
#include <string>
#include <vector>

#include "gts/dataset/types.h"
#include "gts/io/dataset_writer.h"

namespace gts::bop {

// The training split: train/ when it has scenes, else the first other train*/ with scenes;
// never `testSplit` (a dataset whose only scenes are in train/ has them as its test views).
// Empty when there is none.
std::filesystem::path findTrainingSplit(const std::filesystem::path& root,
                                        const std::filesystem::path& testSplit);

// Every annotated instance of every image of `split` becomes a training view of its object in
// `models`; instances of objects not in `models` are counted in a note. Parses the scenes'
// scene_camera.json and scene_gt.json (images are read when a view is). Throws gts::Error
// naming the file for a bad index.
void addTrainingViews(const std::filesystem::path& split, std::vector<ObjectModel>& models,
                      std::vector<std::string>& notes);

// Colour, depth (as an organized cloud), the object's pixels (its mask) and the pose of one
// BOP training view. Throws gts::Error naming the bad file.
TrainingViewData readBopTrainingView(const TrainingView& view);

}  // namespace gts::bop
