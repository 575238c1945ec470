#pragma once
// The TUW layout of the Willow and Challenge datasets (see DESIGN.md, "File formats"): its
// writer, and reading the training views that DatasetBackend has no call for.
//
// What the writer produces under `root` (our spelling; the reader also accepts the distributed
// willow_models/, willow_test_set/, willow_annotations/willow/ and challenge_* spellings):
//   models/object_NN/3D_model.pcd       model cloud (N x 1; the mesh vertices when only a mesh
//                                       is given, since TUW tools need the file)
//   models/object_NN/mesh.ply           the mesh, when there is one (our extension)
//   models/object_NN/views/cloud_XXXX.pcd, object_indices_XXXX.txt, pose_XXXX.txt (camera ->
//                                       object), cloud_XXXX.png (colour, our extension)
//   test_set/T_NN_<name>/cloud_XXXXXXXXXX.pcd, pose_XXXXXXXXXX.txt (camera -> scene, ours)
//   annotations/T_NN_<name>/cloud_XXXXXXXXXX_object_NN_K.txt (model -> camera) and
//                                       cloud_XXXXXXXXXX_occlusion_object_NN_K.txt (1 - visible)
//   gtstudio_dataset.json               labels + provenance + gravity (gts::LabelSidecar)
#include <filesystem>
#include <memory>

#include "gts/dataset/types.h"
#include "gts/io/dataset_writer.h"

namespace gts {

// Prepares `root` (gts::prepareOutputFolder with options.force); every file is written
// atomically. Throws gts::Error.
std::unique_ptr<DatasetWriter> makeWillowWriter(const std::filesystem::path& root,
                                                const WriterOptions& options = {});

// Loads one training view of an object: cloud, colour (the PNG when there is one, else the
// cloud's colours), object pixel indices (text, or PCD with an `idx` field), pose (16 numbers,
// or 17 with a leading extra one) and intrinsics fitted to the cloud. Throws gts::Error naming
// the bad file.
TrainingViewData readWillowTrainingView(const TrainingView& view);

}  // namespace gts
