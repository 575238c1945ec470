#pragma once
// Product-like textures made by the generator itself with OpenCV drawing: brand text in several
// Hershey fonts and sizes, logos from shapes, stripes, gradients, barcodes, and optionally crops
// of photos. Every face is drawn on a canvas with the face's true aspect ratio and then resized
// into its atlas region, so text is undistorted on the mesh.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gts/synth/meshes.h"
#include "gts/synth/rng.h"

namespace gts::synth {

// Photos to crop textures from (sorted by file name so the choice is deterministic).
class PhotoLibrary {
 public:
  PhotoLibrary() = default;
  // Loads every .jpg/.jpeg/.png/.bmp in `dir`; an empty path gives an empty library. Throws
  // gts::Error when `dir` is given but is not a folder.
  explicit PhotoLibrary(const std::filesystem::path& dir);
  bool empty() const { return photos_.empty(); }
  std::size_t size() const { return photos_.size(); }
  // A crop of photo `index` (mod size) with the aspect of `size`, resized to `size`.
  cv::Mat crop(std::size_t index, cv::Size size, Rng& rng) const;

 private:
  std::vector<cv::Mat> photos_;
};

// What makes one object's look. Look-alike family members share everything but `hue`.
struct TextureDesign {
  std::uint64_t layoutSeed = 0;  // drives text, fonts, logo, bands
  double hue = 0;                // degrees, the main colour
  double saturation = 0.8;
  bool lowTexture = false;  // flat colour with one small label
  int photo = -1;           // photo index for a picture panel, or -1
};

// BGR colour from hue (degrees), saturation and value in [0, 1].
cv::Scalar hsvColor(double hueDeg, double s, double v);

// Drawing helpers (shared by the product textures).
void fillGradient(cv::Mat& img, const cv::Rect& r, const cv::Scalar& top, const cv::Scalar& bottom);
// Draws `text` as large as fits in `box`, centred. Returns the box actually used.
cv::Rect drawFittedText(cv::Mat& img, const std::string& text, const cv::Rect& box, int font,
                        const cv::Scalar& color, double thicknessScale = 1.0);
void drawLogo(cv::Mat& img, cv::Point centre, int radius, int shape, const cv::Scalar& a,
              const cv::Scalar& b);
void drawBarcode(cv::Mat& img, const cv::Rect& r, Rng& rng);
// Several lines of small pseudo text, like an ingredients list.
void drawTextLines(cv::Mat& img, const cv::Rect& r, const cv::Scalar& color, Rng& rng);
std::string brandName(Rng& rng);
std::string pseudoWord(Rng& rng, int syllables);
int pickFont(Rng& rng);

// Smooth value noise in [0, 1]: cells.width x cells.height random values interpolated to `size`
// (unequal cell counts give streaks, e.g. wood fibres).
cv::Mat valueNoise(cv::Size size, cv::Size cells, Rng& rng);

cv::Mat makeBoxTexture(const TextureDesign& design, double w, double d, double h,
                       const Atlas& atlas, const PhotoLibrary& photos);
cv::Mat makeCanTexture(const TextureDesign& design, double radius, double height,
                       const Atlas& atlas, const PhotoLibrary& photos);
// labelBottom/labelTop: the label band's height range; capStart: where the cap begins.
cv::Mat makeBottleTexture(const TextureDesign& design, double radius, double height,
                          double labelBottom, double labelTop, double capStart, const Atlas& atlas,
                          const PhotoLibrary& photos);
// Wood or cloth, square, for the table top.
cv::Mat makeTableTexture(Rng& rng, int size);

}  // namespace gts::synth
