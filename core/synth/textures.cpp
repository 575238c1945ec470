// Drawing primitives, photo crops and the table texture. The product designs built from these
// are in product_textures.cpp.
#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"
#include "gts/synth/textures.h"

namespace fs = std::filesystem;

namespace gts::synth {

PhotoLibrary::PhotoLibrary(const fs::path& dir) {
  if (dir.empty()) return;
  if (!fs::is_directory(dir)) throw Error(dir, "texture folder does not exist");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp")
      files.push_back(e.path());
  }
  // directory_iterator order is unspecified; sorting keeps the dataset deterministic.
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    cv::Mat img;
    try {
      img = cv::imread(f.string(), cv::IMREAD_COLOR);
    } catch (const cv::Exception&) {
      continue;  // too large or corrupt: like an unreadable file, not a photo to crop from
    }
    if (!img.empty() && img.cols >= 32 && img.rows >= 32) photos_.push_back(img);
  }
}

cv::Mat PhotoLibrary::crop(std::size_t index, cv::Size size, Rng& rng) const {
  const cv::Mat& img = photos_[index % photos_.size()];
  const double aspect = double(size.width) / size.height;
  // The largest crop of that aspect, then a random 40-100 % of it at a random place.
  int cw = img.cols, ch = static_cast<int>(std::lround(img.cols / aspect));
  if (ch > img.rows) {
    ch = img.rows;
    cw = static_cast<int>(std::lround(img.rows * aspect));
  }
  const double f = rng.uniform(0.4, 1.0);
  cw = std::max(8, static_cast<int>(cw * f));
  ch = std::max(8, static_cast<int>(ch * f));
  const int x = rng.uniformInt(0, img.cols - cw), y = rng.uniformInt(0, img.rows - ch);
  cv::Mat out;
  cv::resize(img(cv::Rect(x, y, cw, ch)), out, size, 0, 0, cv::INTER_AREA);
  return out;
}

cv::Scalar hsvColor(double hueDeg, double s, double v) {
  double h = std::fmod(hueDeg, 360.0);
  if (h < 0) h += 360.0;
  const double c = v * s, x = c * (1 - std::fabs(std::fmod(h / 60.0, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h / 60.0)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  return cv::Scalar(255 * (b + m), 255 * (g + m), 255 * (r + m));
}

void fillGradient(cv::Mat& img, const cv::Rect& r, const cv::Scalar& top,
                  const cv::Scalar& bottom) {
  for (int y = 0; y < r.height; ++y) {
    const double a = r.height > 1 ? double(y) / (r.height - 1) : 0.0;
    cv::line(img, {r.x, r.y + y}, {r.x + r.width - 1, r.y + y}, top * (1 - a) + bottom * a, 1);
  }
}

cv::Rect drawFittedText(cv::Mat& img, const std::string& text, const cv::Rect& box, int font,
                        const cv::Scalar& color, double thicknessScale) {
  int baseline = 0;
  const cv::Size unit = cv::getTextSize(text, font, 1.0, 1, &baseline);
  const double scale = std::min(box.width / double(std::max(1, unit.width)),
                                box.height / double(std::max(1, unit.height + baseline)));
  const int thickness = std::max(1, static_cast<int>(std::lround(scale * 1.6 * thicknessScale)));
  const cv::Size sz = cv::getTextSize(text, font, scale, thickness, &baseline);
  const cv::Point org(box.x + (box.width - sz.width) / 2,
                      box.y + (box.height + sz.height - baseline) / 2);
  cv::putText(img, text, org, font, scale, color, thickness, cv::LINE_AA);
  return {org.x, org.y - sz.height, sz.width, sz.height + baseline};
}

void drawLogo(cv::Mat& img, cv::Point c, int radius, int shape, const cv::Scalar& a,
              const cv::Scalar& b) {
  constexpr double kPi = 3.14159265358979323846;
  auto star = [&](int points, double inner) {
    std::vector<cv::Point> poly;
    for (int k = 0; k < 2 * points; ++k) {
      const double ang = kPi * k / points - kPi / 2;
      const double rr = (k % 2 ? inner : 1.0) * radius;
      poly.emplace_back(c.x + static_cast<int>(rr * std::cos(ang)),
                        c.y + static_cast<int>(rr * std::sin(ang)));
    }
    return poly;
  };
  switch (shape % 6) {
    case 0:  // target rings
      for (int k = 4; k >= 1; --k)
        cv::circle(img, c, radius * k / 4, k % 2 ? a : b, -1, cv::LINE_AA);
      break;
    case 1: {  // star in a disk
      cv::circle(img, c, radius, b, -1, cv::LINE_AA);
      const auto poly = star(5, 0.45);
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, a, cv::LINE_AA);
      break;
    }
    case 2: {  // diamond with a bar
      std::vector<cv::Point> d = {
          {c.x, c.y - radius}, {c.x + radius, c.y}, {c.x, c.y + radius}, {c.x - radius, c.y}};
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{d}, a, cv::LINE_AA);
      cv::rectangle(img, {c.x - radius / 2, c.y - radius / 8}, {c.x + radius / 2, c.y + radius / 8},
                    b, -1, cv::LINE_AA);
      break;
    }
    case 3:  // swoosh: two thick arcs
      cv::ellipse(img, c, {radius, radius / 2}, -20, 200, 340, a, std::max(2, radius / 5),
                  cv::LINE_AA);
      cv::ellipse(img, c, {radius * 3 / 4, radius / 3}, -20, 20, 160, b, std::max(2, radius / 6),
                  cv::LINE_AA);
      break;
    case 4: {  // sun: many-pointed star
      const auto poly = star(12, 0.7);
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, a, cv::LINE_AA);
      cv::circle(img, c, radius / 2, b, -1, cv::LINE_AA);
      break;
    }
    default:  // shield: triangle over a rounded rectangle
      cv::rectangle(img, {c.x - radius, c.y - radius}, {c.x + radius, c.y + radius / 3}, b, -1,
                    cv::LINE_AA);
      cv::fillPoly(img,
                   std::vector<std::vector<cv::Point>>{{{c.x - radius, c.y + radius / 3},
                                                        {c.x + radius, c.y + radius / 3},
                                                        {c.x, c.y + radius}}},
                   b, cv::LINE_AA);
      cv::circle(img, {c.x, c.y - radius / 4}, radius / 2, a, -1, cv::LINE_AA);
      break;
  }
}

void drawBarcode(cv::Mat& img, const cv::Rect& r, Rng& rng) {
  cv::rectangle(img, r, cv::Scalar(250, 250, 250), -1);
  const int bars = 30;
  const double unit = r.width * 0.9 / (bars * 2.5);
  double x = r.x + r.width * 0.05;
  const int barBottom = r.y + static_cast<int>(r.height * 0.75);
  for (int k = 0; k < bars && x < r.x + r.width * 0.95; ++k) {
    const double w = unit * rng.uniformInt(1, 3);
    cv::rectangle(img, {static_cast<int>(x), r.y + r.height / 10},
                  {static_cast<int>(x + w) - 1, barBottom}, cv::Scalar(20, 20, 20), -1);
    x += w + unit * rng.uniformInt(1, 2);
  }
  std::string digits;
  for (int k = 0; k < 13; ++k)
    digits += static_cast<char>('0' + rng.uniformInt(0, 9));
  drawFittedText(img, digits,
                 {r.x + r.width / 10, barBottom, r.width * 8 / 10, r.y + r.height - barBottom},
                 cv::FONT_HERSHEY_PLAIN, cv::Scalar(20, 20, 20), 0.5);
}

std::string pseudoWord(Rng& rng, int syllables) {
  static const std::vector<std::string> kOnset = {"b", "c",  "d",  "f",  "g", "k", "l",
                                                  "m", "n",  "p",  "r",  "s", "t", "v",
                                                  "z", "br", "cr", "st", "tr"};
  static const std::vector<std::string> kVowel = {"a", "e", "i", "o", "u", "ea", "io", "y"};
  std::string w;
  for (int k = 0; k < syllables; ++k)
    w += rng.pick(kOnset) + rng.pick(kVowel);
  if (rng.chance(0.4)) w += rng.pick(std::vector<std::string>{"x", "n", "s", "r", "l"});
  return w;
}

std::string brandName(Rng& rng) {
  std::string w = pseudoWord(rng, rng.uniformInt(2, 3));
  const int style = rng.uniformInt(0, 2);
  for (std::size_t k = 0; k < w.size(); ++k)
    if (style == 0 || (style == 1 && k == 0)) w[k] = static_cast<char>(std::toupper(w[k]));
  return w;
}

int pickFont(Rng& rng) {
  static const std::vector<int> kFonts = {
      cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX,         cv::FONT_HERSHEY_COMPLEX,
      cv::FONT_HERSHEY_TRIPLEX, cv::FONT_HERSHEY_SCRIPT_SIMPLEX, cv::FONT_HERSHEY_SCRIPT_COMPLEX,
      cv::FONT_HERSHEY_PLAIN};
  int f = rng.pick(kFonts);
  if (rng.chance(0.25)) f |= cv::FONT_ITALIC;
  return f;
}

void drawTextLines(cv::Mat& img, const cv::Rect& r, const cv::Scalar& color, Rng& rng) {
  const int lineH = std::max(6, r.height / rng.uniformInt(6, 12));
  for (int y = r.y; y + lineH <= r.y + r.height; y += lineH + lineH / 3) {
    std::string line;
    while (static_cast<int>(line.size()) < 40)
      line += pseudoWord(rng, rng.uniformInt(1, 3)) + " ";
    const int width = static_cast<int>(r.width * rng.uniform(0.6, 1.0));
    // Left-aligned, scaled to fit the line's box.
    int baseline = 0;
    const cv::Size unit = cv::getTextSize(line, cv::FONT_HERSHEY_PLAIN, 1.0, 1, &baseline);
    const double scale =
        std::min(width / double(unit.width), lineH / double(unit.height + baseline));
    cv::putText(img, line, {r.x, y + lineH - static_cast<int>(baseline * scale)},
                cv::FONT_HERSHEY_PLAIN, scale, color, 1, cv::LINE_AA);
  }
}

cv::Mat valueNoise(cv::Size size, cv::Size cells, Rng& rng) {
  cv::Mat low(cells.height + 3, cells.width + 3, CV_32F);
  for (int y = 0; y < low.rows; ++y)
    for (int x = 0; x < low.cols; ++x)
      low.at<float>(y, x) = static_cast<float>(rng.uniform());
  cv::Mat big;
  cv::resize(low, big,
             cv::Size(size.width * (cells.width + 3) / cells.width,
                      size.height * (cells.height + 3) / cells.height),
             0, 0, cv::INTER_CUBIC);
  // Crop away the borders, where cubic interpolation clamps.
  const int ox = (big.cols - size.width) / 2, oy = (big.rows - size.height) / 2;
  cv::Mat out = big(cv::Rect(ox, oy, size.width, size.height)).clone();
  cv::min(cv::max(out, 0.0), 1.0, out);
  return out;
}

cv::Mat makeTableTexture(Rng& rng, int size) {
  cv::Mat tex(size, size, CV_8UC3);
  const cv::Mat warp = valueNoise({size, size}, {4, 6}, rng);
  const cv::Mat fine = valueNoise({size, size}, {64, 64}, rng);
  if (rng.chance(0.6)) {
    // Wood: planks along x, each with fine, slightly wavy grain lines along x and streaky
    // fibres (noise stretched along the grain), separated by dark seams.
    const cv::Mat fibre = valueNoise({size, size}, {6, 300}, rng);
    const double hue = rng.uniform(22, 38), freq = rng.uniform(60, 110);
    const cv::Scalar light = hsvColor(hue, rng.uniform(0.45, 0.6), rng.uniform(0.65, 0.8));
    const cv::Scalar dark = hsvColor(hue - 5, rng.uniform(0.6, 0.75), rng.uniform(0.35, 0.5));
    const int planks = rng.uniformInt(4, 7);
    std::vector<double> plankShade(planks), plankPhase(planks);
    for (int p = 0; p < planks; ++p) {
      plankShade[p] = rng.uniform(0.88, 1.08);
      plankPhase[p] = rng.uniform(0, 10);
    }
    const int plankH = (size + planks - 1) / planks;
    for (int y = 0; y < size; ++y) {
      auto* row = tex.ptr<cv::Vec3b>(y);
      const int p = y / plankH;
      const bool seam = y % plankH < 2;
      for (int x = 0; x < size; ++x) {
        const double t = double(y) / size * freq + plankPhase[p] + 1.2 * warp.at<float>(y, x);
        double g = 0.5 + 0.5 * std::sin(6.283185307179586 * t);
        g = std::pow(g, 4.0) * 0.55 + 0.3 * fibre.at<float>(y, x) + 0.15 * fine.at<float>(y, x);
        const double shade = seam ? 0.45 : plankShade[p];
        for (int c = 0; c < 3; ++c)
          row[x][c] = cv::saturate_cast<uchar>((light[c] * (1 - g) + dark[c] * g) * shade);
      }
    }
  } else {
    // Cloth: a woven base colour with a gingham check of a second colour.
    const double hue = rng.uniform(0, 360);
    const cv::Scalar base = hsvColor(hue, rng.uniform(0.1, 0.5), rng.uniform(0.55, 0.85));
    const cv::Scalar check = hsvColor(hue + rng.uniform(-40, 40), 0.6, 0.45);
    const int period = rng.uniformInt(40, 90);
    for (int y = 0; y < size; ++y) {
      auto* row = tex.ptr<cv::Vec3b>(y);
      for (int x = 0; x < size; ++x) {
        const bool bx = (x / (period / 2)) % 2 == 0, by = (y / (period / 2)) % 2 == 0;
        const double a = (bx ? 0.35 : 0.0) + (by ? 0.35 : 0.0);
        const double weave =
            ((x / 2 + y / 2) % 2 ? 0.92 : 1.04) * (0.9 + 0.2 * fine.at<float>(y, x));
        for (int c = 0; c < 3; ++c)
          row[x][c] = cv::saturate_cast<uchar>((base[c] * (1 - a) + check[c] * a) * weave);
      }
    }
  }
  return tex;
}

}  // namespace gts::synth
