// TEMPORARY debugging, deleted before handing over.
#include <gtest/gtest.h>
#include <cstdlib>
#include <iostream>
#include <opencv2/core.hpp>
#include "gts/io/open_dataset.h"
#include <opencv2/imgcodecs.hpp>
#include "gts/render/renderer.h"
#include "gts/visibility/visibility.h"

namespace gts {
TEST(ZZScratch, ErrorPixels) {
  const char* dir = std::getenv("GTS_SCRATCH_DS");
  if (!dir) GTEST_SKIP();
  auto ds = openDataset(dir);
  Renderer r;
  std::map<int, int> h;
  for (auto& m : ds->models()) h[m.id] = r.addMesh(ds->mesh(m.id));
  for (std::size_t s = 0; s < ds->scenes().size(); ++s)
    for (std::size_t v = 0; v < ds->scenes()[s].views.size(); ++v) {
      auto view = ds->view(s, v);
      std::vector<int> handles;
      for (auto& g : view->instances) handles.push_back(h.at(g.objectId));
      VisibilityOptions o;
      auto vis = computeVisibility(r, *view, handles, o);
      for (std::size_t i = 0; i < view->instances.size(); ++i) {
        const auto& iv = vis.instances[i];
        double err = iv.occluderAwareFraction - *view->instances[i].visibleFraction;
        if (std::fabs(err) < 0.1) continue;
        // per class: exact visible vs not
        int cnt[5][2] = {};
        const cv::Mat& ex = view->masksVisib[i];
        for (int y = 0; y < 480; ++y)
          for (int x = 0; x < 640; ++x) {
            int c = iv.classes.at<uchar>(y, x);
            if (!c) continue;
            cnt[c][ex.at<uchar>(y, x) ? 1 : 0]++;
          }
        std::cout << "scene " << view->sceneId << " view " << view->viewId << " obj "
                  << view->instances[i].objectId << " exact " << *view->instances[i].visibleFraction
                  << " aware " << iv.occluderAwareFraction << " all " << iv.bop.pxCountAll
                  << " noDepthOcc " << iv.pxNoDepthOccluded << " z " << view->instances[i].pose.translation().z() << "\n";
        {
          cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
          for (int y = 0; y < 480; ++y)
            for (int x = 0; x < 640; ++x) {
              int c = iv.classes.at<uchar>(y, x);
              bool e = ex.at<uchar>(y, x);
              cv::Vec3b col(0, 0, 0);
              if (c == 1) col = {0, 200, 0};
              if (c == 2) col = {200, 0, 0};
              if (c == 3) col = {0, 0, 200};
              if (c == 4) col = e ? cv::Vec3b(0, 255, 255) : cv::Vec3b(255, 0, 255);
              if (!c) { float d = view->depth.at<float>(y, x); int g = d > 0 ? int(255 - 100 * d) : 0; col = {uchar(g/3), uchar(g/3), uchar(g/3)}; }
              img.at<cv::Vec3b>(y, x) = col;
            }
          cv::imwrite("/tmp/vis-scratch/s" + std::to_string(view->sceneId) + "v" + std::to_string(view->viewId) + "o" + std::to_string(view->instances[i].objectId) + ".png", img);
          cv::imwrite("/tmp/vis-scratch/rgb_s" + std::to_string(view->sceneId) + "v" + std::to_string(view->viewId) + ".png", view->color);
        }
        const char* names[] = {"", "Visible", "OccLab", "OccUnlab", "NoDepth"};
        for (int c = 1; c < 5; ++c)
          std::cout << "   " << names[c] << ": exact-visible " << cnt[c][1] << " exact-hidden " << cnt[c][0] << "\n";
      }
    }
}
}  // namespace gts
