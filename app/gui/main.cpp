// gtstudio: the GUI. `gtstudio PATH` opens PATH; with no argument it opens the demo dataset that
// the Quick-start command generates (~/.local/share/gtstudio/demo).
#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QIcon>
#include <QStandardPaths>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTimer>

#include "gts/ui/application.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/main_window.h"

int main(int argc, char** argv) {
  // VTK needs its OpenGL format set before the application creates any context.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  gts::ui::Application app(argc, argv);
  QApplication::setApplicationName("gtstudio");
  QApplication::setOrganizationName("gtstudio");
  QApplication::setApplicationVersion(GTS_VERSION);
  // The installed menu entry and icon (packaging/linux) are found by this id.
  QGuiApplication::setDesktopFileName("org.gtstudio.GTStudio");
  QApplication::setWindowIcon(QIcon::fromTheme("org.gtstudio.GTStudio"));

  QCommandLineParser parser;
  parser.setApplicationDescription("GT Studio: inspect and correct RGB-D dataset ground truth");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(
      "path", "Dataset folder or project (*.gtsproj) to open (default: the demo dataset)");
  QCommandLineOption quitAfter("quit-after-ms", "Quit after N milliseconds (for smoke tests)", "N");
  parser.addOption(quitAfter);
  QCommandLineOption models(
      "models", "Detector models folder to use (default: the dataset's cache folder)", "FOLDER");
  parser.addOption(models);
  parser.process(app);

  QString path;
  if (!parser.positionalArguments().isEmpty()) {
    path = parser.positionalArguments().front();
  } else {
    path = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation) + "/gtstudio/demo";
  }

  gts::ui::MainWindow window;
  if (parser.isSet(models)) window.detection()->setModelsFolder(parser.value(models));
  QObject::connect(&app, &gts::ui::Application::unexpectedError, &window,
                   [&window](const QString& message) { window.showUnexpectedError(message); });
  window.show();
  // A session that did not end normally left its unsaved corrections behind: offer them first.
  // (Not in scripted runs, which have nobody to answer.)
  const QString crashed = gts::ui::MainWindow::recoverableAutosave();
  if (!crashed.isEmpty() && !parser.isSet(quitAfter) && window.offerRecovery(crashed)) {
    // the restored work opens its own dataset
  } else if (path.endsWith(".gtsproj") && QFileInfo::exists(path))
    window.openProject(path);
  else if (QDir(path).exists())
    window.openDataset(path);
  else
    window.statusBar()->showMessage("No dataset at " + path +
                                    " — use File → Open dataset, or make the demo with "
                                    "`gtstudio-cli synth --preset demo --out " +
                                    path + "`");
  if (parser.isSet(quitAfter))
    QTimer::singleShot(parser.value(quitAfter).toInt(), &app, &QApplication::quit);
  return app.exec();
}
