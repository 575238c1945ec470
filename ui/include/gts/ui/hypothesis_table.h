#pragma once
// The Hypotheses dock: the current view's hypotheses with object, score, match status and the
// distance to the nearest instance of the object, coloured by status.
#include <QTableWidget>
#include <memory>

#include "gts/ui/view_bundle.h"

namespace gts::ui {

class HypothesisTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit HypothesisTable(QWidget* parent = nullptr);
  void setBundle(std::shared_ptr<const ViewBundle> bundle);
  void selectHypothesis(int index);  // without emitting
  int selectedHypothesis() const;

 Q_SIGNALS:
  void hypothesisSelected(int index);

 private:
  bool updating_ = false;
};

}  // namespace gts::ui
