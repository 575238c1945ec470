#pragma once
// The BOP layout (https://bop.felk.cvut.cz): writer, and the conventions shared by the reader
// (openBopDataset in gts/io/open_dataset.h) and the writer. BOP files hold millimetres; the core
// holds metres, so every length is converted here, at the format boundary.
//
// What the writer produces under `root`:
//   models/obj_NNNNNN.ply          mesh in mm (a point-only PLY when the object has no mesh but a
//                                  model cloud, which is what BOP's ADD/ADI metrics need)
//   models/models_info.json        diameter, min_x/y/z, size_x/y/z in mm; "name" when the object's
//                                  name is not obj_NNNNNN (BOP tools ignore the extra key)
//   camera.json                    intrinsics of the first test view (BOP's per-dataset file),
//                                  only when all test views have the same image size
//   test/SSSSSS/rgb|depth/IIIIII.png, scene_camera.json, scene_gt.json, scene_gt_info.json,
//   test/SSSSSS/mask|mask_visib/IIIIII_MMMMMM.png  (0/255, MMMMMM = position in scene_gt)
//   train/OOOOOO/...               training views of object OOOOOO, as BOP's train split
//   gtstudio_dataset.json          labels + provenance + gravity (gts::LabelSidecar)
//
// scene_gt_info.json holds, per instance in scene_gt order, the full BOP record (bbox_obj,
// bbox_visib, px_count_all, px_count_valid, px_count_visib, visib_fract) when the instance has
// VisibilityStats; only {"visib_fract"} when just its visible fraction is known; {} when neither
// is. Nothing is invented: the reader gives stats only for complete records, so a round trip keeps
// "unknown" unknown. When an instance has both, its visibleFraction is written as visib_fract (it
// is the current value; the stats are what the source carried).
//
// BOP has no instance index: K is the k-th instance of an object in scene_gt order. The writer
// keeps the order of View::instances and records labels in the sidecar under that K, so an
// instance whose source K was out of order (or had gaps) gets a new K, its label going with it.
// Scene names are not kept (BOP names scenes by id); training views are written but not read.
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>

#include "gts/io/dataset_writer.h"

namespace gts {

std::unique_ptr<DatasetWriter> makeBopWriter(const std::filesystem::path& root,
                                             const WriterOptions& options = {});

namespace bop {

// Depth unit written, in mm per PNG count: 0.1 mm resolution up to 6.5535 m. A view whose depth
// goes farther is written with kFarDepthScale (1 mm, up to 65.535 m) so no measurement is lost.
constexpr double kDepthScale = 0.1;
constexpr double kFarDepthScale = 1.0;

// "000042": BOP's six-digit spelling of scene, image and object ids.
std::string id6(int id);
// Name of an object that has none of its own: "obj_000042".
std::string defaultObjectName(int objectId);

// A BOP rotation (9 numbers, row-major) and translation (mm) as a pose in metres, and back.
Eigen::Isometry3d poseFromBop(const double* rowMajorR, const double* tMm);
void poseToBop(const Eigen::Isometry3d& pose, double* rowMajorR, double* tMm);

}  // namespace bop
}  // namespace gts
