// The GUI under a comma-decimal locale (ctest runs this binary with LC_ALL=de_DE.UTF-8, which
// QApplication adopts as a user's desktop would): a Willow dataset opens with its poses read
// exactly, numbers shown to the user all follow the locale, and the export writes every number
// with a decimal point, readable again by any reader.
#include <QVTKOpenGLNativeWidget.h>
#include <QDoubleSpinBox>
#include <QLocale>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QtTest>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <locale>
#include <sstream>

#include "gts/common/progress.h"
#include "gts/dataset/compare.h"
#include "gts/dataset/dataset.h"
#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/instance_table.h"
#include "gts/ui/main_window.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::MainWindow;

namespace {

std::string fileText(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The 16 numbers of a TUW pose file, read the way any tool reads them (C locale).
std::vector<double> poseNumbers(const fs::path& f) {
  std::istringstream in(fileText(f));
  in.imbue(std::locale::classic());
  std::vector<double> v;
  for (double x; in >> x;)
    v.push_back(x);
  return v;
}

}  // namespace

class LocaleTest : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void theProcessRunsUnderACommaLocale() {
    QCOMPARE(QLocale().decimalPoint(), QChar(','));
    char buf[16];
    std::snprintf(buf, sizeof buf, "%g", 0.5);  // what strtod and printf now follow
    QCOMPARE(QString(buf), QString("0,5"));
  }

  void opensShowsAndExportsAWillowDataset() {
    const QString path = gts::uitest::syntheticDataset("locale_willow", gts::SynthOptions::small());
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, path));
    QSignalSpy shown(&w, &MainWindow::viewShown);

    // The poses are the files' numbers to the last digit.
    const fs::path root = path.toStdString();
    const auto& scene = w.dataset()->scenes()[0];
    const auto& g = w.currentBundle()->view->instances.at(0);
    const std::string stem = scene.views[0].cloud.stem().string();
    char tail[64];
    std::snprintf(tail, sizeof tail, "_object_%02d_%d.txt", g.objectId, g.instanceIndex);
    const std::vector<double> file = poseNumbers(root / "annotations" / scene.name / (stem + tail));
    QCOMPARE(int(file.size()), 16);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        QCOMPARE(g.pose.matrix()(r, c), file[std::size_t(4 * r + c)]);

    // What the user reads follows the locale everywhere: the tables as the number boxes.
    w.selectInstance(0);
    const QString fraction = w.instanceTable()
                                 ->model()
                                 ->index(0, gts::ui::InstanceTableModel::Rendered)
                                 .data()
                                 .toString();
    QVERIFY2(fraction.contains(',') && !fraction.contains('.'), qPrintable(fraction));
    const QString field = w.propertiesPanel()->poseField(0)->text();
    QVERIFY2(field.contains(',') && !field.contains('.'), qPrintable(field));
    w.grab().save(QString(GTS_TEST_TMP) + "/locale_de.png");

    // A manual label, then the export: every number in the files has a decimal point.
    shown.clear();
    QTest::keyClick(&w, Qt::Key_3);
    QVERIFY(shown.wait(20000));
    const fs::path out = fs::path(GTS_TEST_TMP) / "locale_export";
    fs::remove_all(out);
    QSignalSpy exported(&w, &MainWindow::exported);
    w.exportCorrected(QString::fromStdString(out.string()), true, true, false);
    QVERIFY2(exported.wait(120000), qPrintable(w.lastError()));
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(out / "willow" / "annotations")) {
      if (!e.is_regular_file()) continue;
      ++files;
      const std::string text = fileText(e.path());
      QVERIFY2(text.find(',') == std::string::npos, e.path().c_str());
    }
    QVERIFY(files > 0);
    // changes.csv: the label change's row, its fractions in columns 9 and 10 with a point.
    std::istringstream csv(fileText(out / "changes.csv"));
    std::string line;
    std::getline(csv, line);
    QVERIFY(line.find("visible_fraction,source_fraction") != std::string::npos);
    int rows = 0;
    while (std::getline(csv, line)) {
      if (line.find(",label,") == std::string::npos) continue;
      ++rows;
      std::vector<std::string> cells;
      std::istringstream fields(line);
      for (std::string cell; std::getline(fields, cell, ',');)
        cells.push_back(cell);
      QVERIFY2(cells.size() >= 10, line.c_str());
      QVERIFY2(cells[8].find('.') != std::string::npos, line.c_str());  // "0.412000"
    }
    QCOMPARE(rows, 1);

    // Read back by the core: the same poses as the source.
    gts::NullProgress quiet;
    gts::CompareOptions poses;
    poses.compareLabels = false;
    poses.fractionTolerance = 1.0;  // recomputed at export
    for (const char* folder : {"willow", "bop"}) {
      const auto reread = gts::openDataset(out / folder);
      const auto cmp = gts::compareGroundTruth(*w.dataset(), *reread, poses, quiet);
      QVERIFY2(cmp.equal(), cmp.differences.empty() ? folder : cmp.differences.front().c_str());
      QCOMPARE(cmp.viewsCompared, int(w.dataset()->viewCount()));
    }
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  LocaleTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_locale.moc"
