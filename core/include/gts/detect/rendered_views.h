#pragma once
// Training views rendered from an object's textured mesh, for datasets that have meshes but no
// training views (a BOP dataset without train/, a folder of models): views around the object
// on three elevation rings and one from the top, as the generator takes its own, rendered with
// the Embree renderer (colour from the texture or vertex colours, lit by a head light) and seen
// through the Kinect-like sensor model, so they look like the test views the detector meets.
#include <memory>
#include <vector>

#include "gts/dataset/mesh.h"
#include "gts/io/dataset_writer.h"

namespace gts::detect {

// Whether a mesh carries colour (a texture or vertex colours): without it the colour and SIFT
// models would describe flat grey.
bool hasColour(const Mesh& mesh);

class RenderedViews {
 public:
  // `count` views (the "about 40"); `seed` makes the sensor noise repeatable.
  RenderedViews(std::shared_ptr<const Mesh> mesh, int count, unsigned seed);
  ~RenderedViews();
  RenderedViews(const RenderedViews&) = delete;
  RenderedViews& operator=(const RenderedViews&) = delete;

  int count() const;
  TrainingViewData view(int index) const;  // thread-safe

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gts::detect
