// BOP test targets (bop_results.h): only which images they name is used here; the per-object
// instance counts are the BOP toolkit's business when it ranks estimates per target.
#include <set>
#include <string>

#include "bop_json.h"
#include "gts/common/error.h"
#include "gts/io/bop_results.h"

namespace gts {

std::vector<HypothesisSet::ViewKey> readBopTargetViews(const std::filesystem::path& file) {
  const bop::json targets = bop::readJsonFile(file);
  if (!targets.is_array())
    throw Error(file, std::string("expected a JSON list of targets, found ") + targets.type_name());
  std::set<HypothesisSet::ViewKey> views;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::string where = "target " + std::to_string(i);
    const int scene = bop::integer(targets[i], "scene_id", file, where);
    const int image = bop::integer(targets[i], "im_id", file, where);
    bop::integer(targets[i], "obj_id", file, where);  // a target names its object
    if (scene < 0 || image < 0) throw Error(file, where + ": ids must not be negative");
    views.emplace(scene, image);
  }
  return {views.begin(), views.end()};
}

}  // namespace gts
