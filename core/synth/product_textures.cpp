// Product designs for boxes, cans and bottles. A design's layout comes from its layoutSeed
// alone and its colours from its hue, so look-alike family members differ only in hue.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "gts/synth/textures.h"

namespace gts::synth {

namespace {

constexpr double kTexelsPerMetre = 2500;  // 0.4 mm texels on the drawing canvases
constexpr double kPi = 3.14159265358979323846;

// A canvas with the physical aspect of a w x h (metres) face, at most 1024 texels a side.
cv::Mat canvas(double w, double h, const cv::Scalar& fill) {
  double s = kTexelsPerMetre;
  s = std::min({s, 1024 / w, 1024 / h});
  const int cw = std::max(16, static_cast<int>(std::lround(w * s)));
  const int ch = std::max(16, static_cast<int>(std::lround(h * s)));
  return cv::Mat(ch, cw, CV_8UC3, fill);
}

void place(cv::Mat& atlas, const cv::Rect& region, const cv::Mat& face) {
  cv::Mat dst = atlas(region);
  cv::resize(face, dst, region.size(), 0, 0, cv::INTER_AREA);
}

cv::Rect frac(const cv::Mat& img, double x0, double y0, double x1, double y1) {
  const int a = static_cast<int>(x0 * img.cols), b = static_cast<int>(y0 * img.rows);
  const int c = static_cast<int>(x1 * img.cols), d = static_cast<int>(y1 * img.rows);
  return cv::Rect(a, b, std::max(1, c - a), std::max(1, d - b));
}

struct Palette {
  cv::Scalar base, dark, light, accent, text;
};

// Everything about a design that is not its hue: drawn once from the layout seed.
struct Layout {
  std::string brand, subtitle, amount;
  int font = 0, subFont = 0, logoShape = 0, background = 0;
  double accentOffset = 180, value = 0.8;
  bool darkText = false, logoLeft = true, twoFronts = true;
  std::vector<std::pair<double, double>> bands;  // height fractions (from the top) of stripes
  std::uint64_t detailSeed = 0;                  // text lines, barcodes
};

Layout makeLayout(std::uint64_t seed) {
  Rng rng(seed);
  Layout l;
  l.brand = brandName(rng);
  l.subtitle = pseudoWord(rng, 2) + " " + pseudoWord(rng, 3);
  static const std::vector<std::string> kUnits = {" g", " ml", " oz", " pcs"};
  l.amount = std::to_string(rng.uniformInt(1, 20) * 25) + rng.pick(kUnits);
  l.font = pickFont(rng);
  l.subFont = pickFont(rng);
  l.logoShape = rng.uniformInt(0, 5);
  l.background = rng.uniformInt(0, 2);
  l.accentOffset = rng.chance(0.5) ? rng.uniform(150, 210) : rng.uniform(30, 70);
  l.value = rng.uniform(0.55, 0.9);
  l.darkText = rng.chance(0.3);
  l.logoLeft = rng.chance(0.5);
  const int nBands = rng.uniformInt(0, 2);
  for (int k = 0; k < nBands; ++k) {
    const double c = rng.uniform(0.35, 0.95), w = rng.uniform(0.02, 0.1);
    l.bands.emplace_back(c - w / 2, c + w / 2);
  }
  l.twoFronts = rng.chance(0.5);
  l.detailSeed = rng.next();
  return l;
}

Palette makePalette(const TextureDesign& d, const Layout& l) {
  Palette p;
  p.base = hsvColor(d.hue, d.saturation, l.value);
  p.dark = hsvColor(d.hue, d.saturation, l.value * 0.4);
  p.light = hsvColor(d.hue, 0.15, 0.95);
  p.accent = hsvColor(d.hue + l.accentOffset, 0.85, 0.9);
  p.text = l.darkText ? hsvColor(d.hue, 0.6, 0.15) : cv::Scalar(250, 250, 250);
  return p;
}

void background(cv::Mat& img, const Layout& l, const Palette& p) {
  const cv::Rect all(0, 0, img.cols, img.rows);
  if (l.background == 0) {
    fillGradient(img, all, p.base, p.dark);
  } else if (l.background == 1) {
    img.setTo(p.base);
  } else {
    img.setTo(p.base);
    const int period = std::max(8, img.cols / 7);
    for (int x = 0; x < img.cols; x += period)
      cv::rectangle(img, {x, 0}, {x + period / 3, img.rows}, p.light * 0.25 + p.base * 0.75, -1);
  }
  for (const auto& [a, b] : l.bands)
    cv::rectangle(img, frac(img, 0, a, 1, b), p.accent, -1);
}

// A small light label with the brand, for low-texture objects and caps.
void smallLabel(cv::Mat& img, const cv::Rect& r, const Layout& l, const Palette& p) {
  cv::rectangle(img, r, p.light, -1);
  cv::rectangle(img, r, p.dark, std::max(1, r.height / 12));
  drawFittedText(img, l.brand,
                 {r.x + r.width / 10, r.y + r.height / 5, r.width * 8 / 10, r.height * 3 / 5},
                 l.font, p.dark);
}

// The main panel of a product: brand, logo, subtitle, amount, optional photo window.
void frontPanel(cv::Mat& img, const TextureDesign& d, const Layout& l, const Palette& p,
                const PhotoLibrary& photos, Rng& rng) {
  background(img, l, p);
  if (d.photo >= 0 && !photos.empty()) {
    const cv::Rect win = frac(img, 0.12, 0.42, 0.88, 0.8);
    photos.crop(static_cast<std::size_t>(d.photo), win.size(), rng).copyTo(img(win));
    cv::rectangle(img, win, p.light, std::max(2, img.cols / 80));
  }
  const bool portrait = img.rows > img.cols;
  const cv::Rect brandBox =
      portrait ? frac(img, 0.08, 0.12, 0.92, 0.3) : frac(img, 0.3, 0.1, 0.95, 0.45);
  drawFittedText(img, l.brand, brandBox, l.font, p.text, 1.2);
  const int logoR = std::max(6, std::min(img.cols, img.rows) / (portrait ? 7 : 4));
  const cv::Point logoC = portrait ? cv::Point(l.logoLeft ? img.cols / 4 : img.cols * 3 / 4,
                                               img.rows * 35 / 100 + logoR)
                                   : cv::Point(img.cols / 6, img.rows / 3);
  drawLogo(img, logoC, logoR, l.logoShape, p.accent, p.light);
  drawFittedText(img, l.subtitle,
                 portrait ? frac(img, 0.15, 0.82, 0.85, 0.88) : frac(img, 0.3, 0.5, 0.9, 0.62),
                 l.subFont, p.text, 0.6);
  drawFittedText(img, l.amount, frac(img, 0.6, 0.9, 0.95, 0.97), cv::FONT_HERSHEY_SIMPLEX, p.text,
                 0.6);
}

// The back of a product: text blocks and a barcode.
void backPanel(cv::Mat& img, const Layout& l, const Palette& p, Rng& rng) {
  img.setTo(p.light * 0.7 + p.base * 0.3);
  drawFittedText(img, l.brand, frac(img, 0.1, 0.04, 0.9, 0.14), l.font, p.dark);
  drawTextLines(img, frac(img, 0.08, 0.2, 0.92, 0.62), p.dark, rng);
  drawBarcode(img, frac(img, 0.15, 0.7, 0.75, 0.92), rng);
}

// A narrow side of a box: background, brand running vertically.
void sidePanel(cv::Mat& img, const Layout& l, const Palette& p, bool barcode, Rng& rng) {
  background(img, l, p);
  cv::Mat rotated(img.cols, img.rows, img.type());
  cv::rotate(img, rotated, cv::ROTATE_90_CLOCKWISE);
  drawFittedText(rotated, l.brand, frac(rotated, 0.08, 0.15, 0.7, 0.85), l.font, p.text);
  cv::rotate(rotated, img, cv::ROTATE_90_COUNTERCLOCKWISE);
  if (barcode) drawBarcode(img, frac(img, 0.1, 0.04, 0.9, 0.16), rng);
}

}  // namespace

cv::Mat makeBoxTexture(const TextureDesign& d, double w, double dep, double h, const Atlas& atlas,
                       const PhotoLibrary& photos) {
  const Layout l = makeLayout(d.layoutSeed);
  const Palette p = makePalette(d, l);
  Rng rng(l.detailSeed);
  cv::Mat tex(atlas.size, CV_8UC3, p.base);
  const double faceW[kBoxFaces] = {w, dep, w, dep, w, w};
  const double faceH[kBoxFaces] = {h, h, h, h, dep, dep};
  for (int f = 0; f < kBoxFaces; ++f) {
    cv::Mat img = canvas(faceW[f], faceH[f], p.base);
    if (d.lowTexture) {
      if (f == kFront) smallLabel(img, frac(img, 0.3, 0.4, 0.7, 0.52), l, p);
    } else if (f == kFront) {
      frontPanel(img, d, l, p, photos, rng);
    } else if (f == kBack) {
      backPanel(img, l, p, rng);
    } else if (f == kRight || f == kLeft) {
      sidePanel(img, l, p, f == kLeft, rng);
    } else {
      img.setTo(f == kTop ? p.base : p.dark);
      drawFittedText(img, l.brand, frac(img, 0.2, 0.3, 0.8, 0.7), l.font, p.text, 0.7);
    }
    place(tex, atlas.regions[f], img);
  }
  return tex;
}

namespace {

// Metal can ends: grey disk with rims, and a pull tab on the top.
cv::Mat canEnd(bool top) {
  cv::Mat img(128, 128, CV_8UC3, cv::Scalar(185, 188, 190));
  cv::circle(img, {64, 64}, 60, cv::Scalar(150, 152, 155), 3, cv::LINE_AA);
  cv::circle(img, {64, 64}, 50, cv::Scalar(205, 207, 210), 2, cv::LINE_AA);
  if (top) {
    cv::ellipse(img, {64, 40}, {14, 22}, 0, 0, 360, cv::Scalar(120, 122, 125), 3, cv::LINE_AA);
    cv::circle(img, {64, 64}, 5, cv::Scalar(110, 110, 110), -1, cv::LINE_AA);
  }
  return img;
}

}  // namespace

cv::Mat makeCanTexture(const TextureDesign& d, double radius, double height, const Atlas& atlas,
                       const PhotoLibrary& photos) {
  const Layout l = makeLayout(d.layoutSeed);
  const Palette p = makePalette(d, l);
  Rng rng(l.detailSeed);
  cv::Mat tex(atlas.size, CV_8UC3, p.base);
  cv::Mat side = canvas(2 * kPi * radius, height, p.base);
  if (d.lowTexture) {
    smallLabel(side, frac(side, 0.2, 0.42, 0.35, 0.55), l, p);
  } else {
    background(side, l, p);
    // Two copies of the front design around the can, so most views show the brand.
    for (int k = 0; k < 2; ++k) {
      const cv::Rect half = frac(side, 0.5 * k, 0, 0.5 * k + 0.5, 1);
      cv::Mat sub = side(half);
      if (k == 1 && !l.twoFronts) {
        drawTextLines(side, frac(side, 0.55, 0.25, 0.8, 0.6), p.text, rng);
        drawBarcode(side, frac(side, 0.82, 0.55, 0.97, 0.85), rng);
      } else {
        cv::Mat front = sub.clone();
        frontPanel(front, d, l, p, photos, rng);
        front.copyTo(sub);
      }
    }
  }
  place(tex, atlas.regions[kSide], side);
  place(tex, atlas.regions[kBottomCap], canEnd(false));
  place(tex, atlas.regions[kTopCap], canEnd(true));
  return tex;
}

cv::Mat makeBottleTexture(const TextureDesign& d, double radius, double height, double labelBottom,
                          double labelTop, double capStart, const Atlas& atlas,
                          const PhotoLibrary& photos) {
  const Layout l = makeLayout(d.layoutSeed);
  const Palette p = makePalette(d, l);
  Rng rng(l.detailSeed);
  // The plastic is a pale tint of the hue; the cap the accent colour.
  const cv::Scalar plastic = hsvColor(d.hue, 0.25, 0.85);
  cv::Mat tex(atlas.size, CV_8UC3, plastic);
  cv::Mat side = canvas(2 * kPi * radius, height, plastic);
  auto rowOf = [&](double z) {
    return static_cast<int>(std::lround(side.rows * (1 - z / height)));
  };
  // Subtle vertical highlights so the plastic is not perfectly flat.
  for (int x = 0; x < side.cols; x += std::max(4, side.cols / 24))
    cv::line(side, {x, 0}, {x, side.rows}, plastic * 0.9, 1);
  const cv::Rect capRect(0, 0, side.cols, std::max(1, rowOf(capStart)));
  side(capRect).setTo(p.accent);
  const int y0 = rowOf(labelTop), y1 = rowOf(labelBottom);
  const cv::Rect label(0, y0, side.cols, std::max(2, y1 - y0));
  cv::Mat band = side(label);
  if (d.lowTexture) {
    band.setTo(plastic);
    smallLabel(band, frac(band, 0.2, 0.3, 0.35, 0.7), l, p);
  } else {
    for (int k = 0; k < 2; ++k) {
      cv::Mat sub = band(frac(band, 0.5 * k, 0, 0.5 * k + 0.5, 1));
      cv::Mat front = sub.clone();
      if (k == 0) {
        frontPanel(front, d, l, p, photos, rng);
      } else {
        backPanel(front, l, p, rng);
      }
      front.copyTo(sub);
    }
  }
  place(tex, atlas.regions[kSide], side);
  cv::Mat bottom(128, 128, CV_8UC3, plastic * 0.8);
  cv::circle(bottom, {64, 64}, 30, plastic * 0.6, 3, cv::LINE_AA);
  place(tex, atlas.regions[kBottomCap], bottom);
  cv::Mat top(128, 128, CV_8UC3, p.accent);
  for (int k = 1; k <= 3; ++k)
    cv::circle(top, {64, 64}, 18 * k, p.accent * 0.75, 2, cv::LINE_AA);
  place(tex, atlas.regions[kTopCap], top);
  return tex;
}

}  // namespace gts::synth
