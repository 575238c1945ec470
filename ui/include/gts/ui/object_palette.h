#pragma once
// One stable, distinct colour per object id, used by every view so that an object has the same
// colour in the 3D view, the 2D overlays and the docks.
#include <QColor>

namespace gts::ui {

QColor objectColor(int objectId);
// Colours of match states, shared by the views and the Hypotheses dock.
QColor truePositiveColor();
QColor falsePositiveColor();
QColor missedColor();

}  // namespace gts::ui
