#pragma once
// The Properties dock: the selected instance's pose as numbers and its model's facts.
#include <QWidget>
#include <memory>

#include "gts/ui/view_bundle.h"

class QLabel;
class QPlainTextEdit;

namespace gts {
class Dataset;
namespace ui {

class PropertiesPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PropertiesPanel(QWidget* parent = nullptr);
  // Shows instance `index` of the bundle's view; -1 (or no bundle) shows nothing selected.
  void showInstance(std::shared_ptr<const ViewBundle> bundle, const Dataset* dataset, int index);
  QString poseText() const;

 private:
  QLabel* object_;
  QLabel* mesh_;
  QLabel* label_;
  QLabel* translation_;
  QLabel* rotation_;
  QPlainTextEdit* matrix_;
};

}  // namespace ui
}  // namespace gts
