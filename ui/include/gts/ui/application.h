#pragma once
// The GUI's QApplication. An exception that escapes a slot or event handler would pass through
// Qt's event loop and end the program (Qt is not exception-safe); this one catches it at the
// outermost level, so a library's unexpected exception costs the user one action, not their
// unsaved work.
#include <QApplication>
#include <QString>

namespace gts::ui {

class Application : public QApplication {
  Q_OBJECT
 public:
  Application(int& argc, char** argv);
  bool notify(QObject* receiver, QEvent* event) override;

 Q_SIGNALS:
  // Emitted (queued, after the failed event) with what went wrong; MainWindow shows it.
  void unexpectedError(const QString& message);
};

}  // namespace gts::ui
