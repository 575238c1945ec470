#pragma once
// Adding, removing and promoting instances as one undo step in every view of a scene. Where the
// scene's views have camera poses an instance is one object of the scene (document.h): an added
// or promoted one goes into every view that has a camera pose, at the pose that view sees it at,
// under one instance index free in all of them; a removed one leaves every view. Where they have
// none, the edit stays in its own view. The instance in the view the user worked in gets the
// label given (a promoted one: Visible, Manual); in the other views it starts Unknown with
// provenance Auto, for the automatic labels to fill in (the user has not looked there).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gts/annotate/commands.h"
#include "gts/dataset/hypothesis.h"

namespace gts {

// Throws gts::Error when the view is not the dataset's.
std::unique_ptr<BatchCommand> makeAddToSceneCommand(const AnnotationDocument& doc, int sceneId,
                                                    int viewId, GtInstance instance,
                                                    std::string reason = {});
// Throws gts::Error when there is no such instance.
std::unique_ptr<BatchCommand> makeRemoveFromSceneCommand(const AnnotationDocument& doc,
                                                         const InstanceKey& key,
                                                         std::string reason = {});
// Each hypothesis with its index in HypothesisSet::forView (all of one view, say its declared
// ones). Those already ground truth are skipped; the batch may be empty.
std::unique_ptr<BatchCommand> makePromoteToSceneCommand(
    const AnnotationDocument& doc, const std::vector<std::pair<Hypothesis, int>>& hypotheses,
    std::string reason = {});

}  // namespace gts
