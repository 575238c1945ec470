#include "gts/ui/properties_panel.h"

#include <QFontDatabase>
#include <QFormLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <cmath>

#include "gts/dataset/dataset.h"

namespace gts::ui {

PropertiesPanel::PropertiesPanel(QWidget* parent) : QWidget(parent) {
  auto* form = new QFormLayout(this);
  object_ = new QLabel("—", this);
  mesh_ = new QLabel("—", this);
  mesh_->setWordWrap(true);
  label_ = new QLabel("—", this);
  translation_ = new QLabel("—", this);
  rotation_ = new QLabel("—", this);
  for (QLabel* l : {object_, mesh_, label_, translation_, rotation_})
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  matrix_ = new QPlainTextEdit(this);
  matrix_->setReadOnly(true);
  matrix_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  matrix_->setLineWrapMode(QPlainTextEdit::NoWrap);
  matrix_->setMaximumHeight(90);
  form->addRow("Object", object_);
  form->addRow("Model", mesh_);
  form->addRow("Visibility", label_);
  form->addRow("Translation (mm)", translation_);
  form->addRow("Rotation (°, XYZ)", rotation_);
  form->addRow("Model → camera", matrix_);
  setObjectName("PropertiesPanel");
}

void PropertiesPanel::showInstance(std::shared_ptr<const ViewBundle> bundle, const Dataset* dataset,
                                   int index) {
  if (!bundle || !bundle->view || index < 0 || index >= int(bundle->view->instances.size())) {
    for (QLabel* l : {object_, mesh_, label_, translation_, rotation_})
      l->setText("—");
    matrix_->clear();
    return;
  }
  const GtInstance& g = bundle->view->instances[index];
  const ObjectModel* m = dataset ? dataset->model(g.objectId) : nullptr;
  object_->setText(QString("%1 (id %2, instance %3)")
                       .arg(m ? QString::fromStdString(m->name) : QString("?"))
                       .arg(g.objectId)
                       .arg(g.instanceIndex));
  const auto& mesh = bundle->meshes[index];
  QString meshText = m && !m->meshFile.empty()
                         ? QString::fromStdString(m->meshFile.filename().string())
                         : QString("no mesh");
  if (mesh) meshText += QString(", %1 triangles").arg(mesh->triangles.size());
  if (m && m->diameter > 0) meshText += QString(", Ø %1 mm").arg(m->diameter * 1000.0, 0, 'f', 1);
  mesh_->setText(meshText);
  QString vis = toString(g.label);
  if (g.visibleFraction) vis += QString(", %1 % visible").arg(*g.visibleFraction * 100, 0, 'f', 1);
  label_->setText(vis + QString(" (%1)").arg(toString(g.provenance)));
  const Eigen::Vector3d t = g.pose.translation() * 1000.0;
  translation_->setText(
      QString("%1, %2, %3").arg(t.x(), 0, 'f', 2).arg(t.y(), 0, 'f', 2).arg(t.z(), 0, 'f', 2));
  const Eigen::Vector3d e = g.pose.rotation().eulerAngles(0, 1, 2) * (180.0 / M_PI);
  rotation_->setText(
      QString("%1, %2, %3").arg(e.x(), 0, 'f', 2).arg(e.y(), 0, 'f', 2).arg(e.z(), 0, 'f', 2));
  QString text;
  const Eigen::Matrix4d mat = g.pose.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c)
      text += QString("%1 ").arg(mat(r, c), 9, 'f', 5);
    text += "\n";
  }
  matrix_->setPlainText(text.trimmed());
}

QString PropertiesPanel::poseText() const {
  return translation_->text();
}

}  // namespace gts::ui
