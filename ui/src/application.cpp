#include "gts/ui/application.h"

#include <QMetaObject>
#include <cstdio>
#include <exception>

namespace gts::ui {

Application::Application(int& argc, char** argv) : QApplication(argc, argv) {}

bool Application::notify(QObject* receiver, QEvent* event) {
  QString message;
  try {
    return QApplication::notify(receiver, event);
  } catch (const std::exception& e) {
    message = QString::fromUtf8(e.what());
  } catch (...) {
    message = "an exception of unknown type";
  }
  std::fprintf(stderr, "gtstudio: unexpected error: %s\n", message.toUtf8().constData());
  // Queued: the dialog must not open inside the event that failed.
  QMetaObject::invokeMethod(
      this, [this, message] { Q_EMIT unexpectedError(message); }, Qt::QueuedConnection);
  return false;
}

}  // namespace gts::ui
