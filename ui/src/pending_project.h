#pragma once
// A project whose dataset is being opened: restored once the dataset is open (private to the
// main window's .cpp files).
#include <QString>

#include "gts/annotate/project.h"

namespace gts::ui {

struct PendingProject {
  QString file;  // the project file the work belongs to (empty: untitled)
  Project project;
  bool restored = false;  // from an autosave: its corrections are unsaved changes
  // The open work reopened with models attached: its corrections carried over, unsaved.
  bool attaching = false;
};

}  // namespace gts::ui
