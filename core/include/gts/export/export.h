#pragma once
// The export of corrected ground truth: an annotation document's effective instances (the source
// dataset with the user's corrections applied), their visibility recomputed on the corrected
// poses, written as the label sets the paper evaluates, in the formats people already use.
//
// What exportCorrected writes under OUT:
//   willow/       a complete TUW dataset (gts/io/willow_format.h) with every corrected instance;
//                 occlusion files hold 1 - visible fraction
//   willow-vis/   the same without the fully occluded instances (gtRole(inst, LabelSet::Vis) ==
//                 Absent): the paper's Willow-Vis
//   willow-20/    only the instances counted by Willow-20 (gtRole(inst, LabelSet::Twenty) ==
//                 Counted: at least policy.twentyThreshold visible and not labelled Ignore)
//   bop/          a BOP dataset (gts/io/bop_format.h) with every corrected instance: scene_gt,
//                 scene_gt_info (pixel counts and boxes of the recomputed visibility), masks
//   changes.md    what the export changed against the source, per scene and in total
//   changes.csv   one row per change of one instance (ChangeSummary::toCsv)
// The TUW folders keep each instance's K (the document's instance index, which identifies a
// scene instance across views); BOP has no K, so bop/ numbers the instances of an object 0, 1,
// ... in view order (gts/io/bop_format.h) and differs from willow/ in K only where a removal or
// an addition left a gap.
// willow-vis/ and willow-20/ hold their own annotations and label sidecar, but share the test-set
// clouds and the models of willow/ by hard links (a copy where the file system cannot link), so
// the clouds are written once; each still opens as a complete TUW dataset. GT Studio's writers
// replace files by rename, which gives the replaced file a new inode, so rewriting a file in one
// folder never changes the others.
//
// The export is built in a hidden sibling folder (.OUT.export-*) and renamed to OUT only when
// complete: a cancelled or failed export leaves no OUT that looks complete, and a failed export
// with `force` leaves the previous OUT as it was. The source dataset is only read.
//
// Visibility (recomputeVisibility): every instance whose object has a mesh is rendered at its
// corrected pose against the view's observed depth (computeInstancesVisibility, all instances of
// the view as occluders), which gives its BOP stats, masks and visible fraction. An instance whose
// provenance is not Manual then gets the policy's label (applyPolicy, provenance Auto). A Manual
// instance keeps its label; it keeps its fraction too when the user's correction gave one, and
// gets the computed one otherwise (the source's fraction belongs to the source's pose and
// label). Instances without a mesh, or all of them without recomputeVisibility, are exported as
// the document has them; their masks are the source's while their pose is the source's.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "gts/annotate/document.h"
#include "gts/common/progress.h"
#include "gts/dataset/shard.h"
#include "gts/eval/matching.h"
#include "gts/export/change_summary.h"
#include "gts/visibility/dataset_visibility.h"

namespace gts {

// The names under OUT.
struct ExportLayout {
  static constexpr const char* kWillow = "willow";
  static constexpr const char* kWillowVis = "willow-vis";
  static constexpr const char* kWillow20 = "willow-20";
  static constexpr const char* kBop = "bop";
  static constexpr const char* kChangesMd = "changes.md";
  static constexpr const char* kChangesCsv = "changes.csv";
};

struct ExportOptions {
  bool willow = true;  // willow/, willow-vis/, willow-20/
  bool bop = true;     // bop/
  bool force = false;  // replace a non-empty OUT
  // Recompute fractions, stats and masks, and auto labels of the instances not labelled Manual.
  bool recomputeVisibility = true;
  // Rule, delta and policy; policy.twentyThreshold is also Willow-20's threshold. `threads` is
  // not used: views are exported one after the other, each view's renders on all cores.
  DatasetVisibilityOptions visibility;
  // Export only this shard's scenes (every N-th from the K-th; every model still) with a
  // manifest (gts/io/shard_folder.h); `merge export` joins the shards into the whole export.
  Shard shard;
};

struct ExportReport {
  ChangeSummary summary;
  // The folders and files written, as final paths under OUT (willow/ ... changes.csv).
  std::vector<std::filesystem::path> written;
  std::vector<std::string> notes;  // e.g. objects without a mesh, whose instances were kept
  // What was cleaned up beside OUT first (working folders of killed runs); not part of the
  // export's own record (changes.md), which must not depend on what happened before.
  std::vector<std::string> cleanup;
  int views = 0;
  int computedInstances = 0;  // instances whose visibility was recomputed
  int keptInstances = 0;      // exported as the document has them (no mesh, or no recompute)
  // Files of willow/ that willow-vis/ and willow-20/ share by hard link, or hold as copies.
  std::size_t linkedFiles = 0, copiedFiles = 0;
  double seconds = 0;  // wall time
};

// Whether an exported instance belongs to a label set's folder: Original keeps every instance,
// Vis every one that is not Absent, Twenty the Counted ones (minVisibleFraction =
// twentyThreshold). The one rule the export and its tests share with the scoring.
bool inExportedLabelSet(const GtInstance& instance, LabelSet set, double twentyThreshold);

// Writes the export described above. `doc` is read throughout and is not thread-safe (its source
// cache fills lazily): a GUI running this off its thread hands it a copy of the document.
// Throws gts::Error naming the folder when OUT is not empty (unless options.force), overlaps the
// source dataset, or cannot be written, and when a source file is bad; gts::Cancelled when
// `progress` asks to stop (checked between parts and views). Progress is reported per model part
// and per view across the whole export.
ExportReport exportCorrected(const AnnotationDocument& doc, const std::filesystem::path& out,
                             const ExportOptions& options, ProgressSink& progress);

}  // namespace gts
