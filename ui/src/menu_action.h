#pragma once
// A menu entry with a window-wide shortcut, named so that tests and the shortcut list find it
// (private to ui/src: each controller adds its own entries with it).
#include <QAction>
#include <QKeySequence>
#include <QMenu>
#include <QString>

namespace gts::ui {

inline QAction* addMenuAction(QMenu* menu, const QString& name, const QString& text,
                              const QKeySequence& shortcut) {
  QAction* a = menu->addAction(text);
  a->setObjectName(name);
  a->setShortcut(shortcut);
  a->setShortcutContext(Qt::ApplicationShortcut);
  return a;
}

}  // namespace gts::ui
