#include "gts/ui/properties_panel.h"

#include <QDoubleSpinBox>
#include <QFontDatabase>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <cmath>

#include "gts/dataset/dataset.h"
#include "number_text.h"

namespace gts::ui {

namespace {
constexpr double kDeg = M_PI / 180.0;

// XYZ Euler angles (R = Rx(a) Ry(b) Rz(c)) in degrees, each in (-180, 180] and b in [-90, 90]:
// of the two triples that give every rotation, the one that stays near zero for small turns.
// (Eigen's eulerAngles keeps a in [0, 180], so a small negative tilt would read 179, 180, -180.)
Eigen::Vector3d eulerXyzDeg(const Eigen::Matrix3d& r) {
  const auto wrap = [](double a) { return std::remainder(a, 2 * M_PI); };
  Eigen::Vector3d e = r.eulerAngles(0, 1, 2);
  e = Eigen::Vector3d(wrap(e[0]), wrap(e[1]), wrap(e[2]));
  if (std::abs(e[1]) > M_PI / 2)
    e = Eigen::Vector3d(wrap(e[0] + M_PI), wrap(M_PI - e[1]), wrap(e[2] + M_PI));
  return e / kDeg;
}

QString matrixText(const Eigen::Isometry3d& pose) {
  QString text;
  const Eigen::Matrix4d mat = pose.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c)
      text += QString("%1 ").arg(decimalText(mat(r, c), 5), 9);
    text += "\n";
  }
  return text.trimmed();
}
}  // namespace

PropertiesPanel::PropertiesPanel(QWidget* parent) : QWidget(parent) {
  auto* form = new QFormLayout(this);
  object_ = new QLabel("—", this);
  mesh_ = new QLabel("—", this);
  label_ = new QLabel("—", this);
  automatic_ = new QLabel("—", this);
  sensitivity_ = new QLabel("—", this);
  review_ = new QLabel("—", this);
  alignment_ = new QLabel(this);
  for (QLabel* l : {object_, mesh_, label_, automatic_, sensitivity_, review_, alignment_}) {
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->setWordWrap(true);
  }
  form->addRow("Object", object_);
  form->addRow("Model", mesh_);
  form->addRow("Label", label_);
  form->addRow("Automatic", automatic_);
  form->addRow("Sensitivity", sensitivity_);
  form->addRow("Review", review_);

  // Pose fields: Enter or leaving a field applies; the step is the keyboard nudge (1 mm, 1°).
  const char* names[] = {"x (mm)", "y (mm)", "z (mm)", "about x (°)", "about y (°)", "about z (°)"};
  for (int i = 0; i < 6; ++i) {
    auto* f = new QDoubleSpinBox(this);
    f->setObjectName(QString("poseField%1").arg(i));
    f->setToolTip(names[i]);
    f->setDecimals(2);
    f->setSingleStep(1.0);
    f->setRange(i < 3 ? -1e5 : -360.0, i < 3 ? 1e5 : 360.0);
    f->setKeyboardTracking(false);  // one edit per number typed, not one per digit
    f->setMaximumWidth(110);        // three to a row in a dock of ordinary width
    connect(f, &QDoubleSpinBox::editingFinished, this, [this, f, i] {
      // Leaving a field also ends its editing: only a value the user changed is an edit.
      if (updating_ || !f->isEnabled() || f->value() == shownValues_[i]) return;
      const Eigen::Isometry3d pose = enteredPose(i);
      if (!pose.isApprox(shown_, 1e-12)) Q_EMIT poseEntered(pose);
    });
    fields_[i] = f;
  }
  for (int row = 0; row < 2; ++row) {
    auto* line = new QHBoxLayout;
    for (int i = 0; i < 3; ++i)
      line->addWidget(fields_[row * 3 + i]);
    form->addRow(row == 0 ? "Translation (mm)" : "Rotation (°, XYZ)", line);
  }
  snap_ = new QPushButton("Snap (ICP)", this);
  snap_->setObjectName("snapButton");
  snap_->setToolTip(
      "Refine the pose with point-to-plane ICP on the observed points near the model");
  place_ = new QPushButton("Place by points…", this);
  place_->setObjectName("placeButton");
  place_->setToolTip(
      "Rough placement: click pairs of points, on the model's outline and then where it belongs "
      "in the image; three pairs or more");
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(snap_);
  buttons->addWidget(place_);
  form->addRow("Align", buttons);
  form->addRow("", alignment_);
  connect(snap_, &QPushButton::clicked, this, &PropertiesPanel::snapRequested);
  connect(place_, &QPushButton::clicked, this, &PropertiesPanel::placeRequested);

  matrix_ = new QPlainTextEdit(this);
  matrix_->setReadOnly(true);
  matrix_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  matrix_->setLineWrapMode(QPlainTextEdit::NoWrap);
  matrix_->setMaximumHeight(90);
  form->addRow("Model → camera", matrix_);
  setObjectName("PropertiesPanel");
  setFieldsEnabled(false);
}

void PropertiesPanel::setFieldsEnabled(bool on) {
  for (auto* f : fields_)
    f->setEnabled(on);
  snap_->setEnabled(on);
  place_->setEnabled(on);
}

void PropertiesPanel::showInstance(std::shared_ptr<const ViewBundle> bundle, const Dataset* dataset,
                                   int index) {
  if (!bundle || !bundle->view || index < 0 || index >= int(bundle->view->instances.size())) {
    for (QLabel* l : {object_, mesh_, label_, automatic_, sensitivity_, review_})
      l->setText("—");
    matrix_->clear();
    setFieldsEnabled(false);
    for (auto* f : fields_)
      f->clear();  // no numbers of an instance that is not shown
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
  if (m && m->diameter > 0)
    meshText += QString(", Ø %1 mm").arg(decimalText(m->diameter * 1000.0, 1));
  mesh_->setText(meshText);
  QString vis = toString(g.label);
  if (g.visibleFraction)
    vis += QString(", %1 % visible").arg(decimalText(*g.visibleFraction * 100, 1));
  label_->setText(vis + QString(" (%1)").arg(toString(g.provenance)));

  // What the rendering says now, for the pose as it is (occluder-aware rule, default policy).
  const std::size_t i = std::size_t(index);
  if (i < bundle->autoLabel.size() && bundle->autoLabel[i] != VisibilityLabel::Unknown) {
    automatic_->setText(QString("%1, %2 % visible")
                            .arg(toString(bundle->autoLabel[i]))
                            .arg(decimalText(bundle->autoFraction[i] * 100, 1)));
    review_->setText(bundle->needsReview[i]
                         ? "needs review: " + QString::fromStdString(bundle->reviewReason[i])
                         : QString("no"));
  } else {
    automatic_->setText("— (no mesh)");
    review_->setText("—");
  }
  QStringList deltas;
  if (bundle->visibility && i < bundle->visibility->instances.size())
    for (const DeltaCounts& d : bundle->visibility->instances[i].sensitivity)
      deltas << QString("%1 mm: %2 %")
                    .arg(decimalText(d.delta * 1000, 0))
                    .arg(decimalText(d.occluderAwareFraction * 100, 1));
  sensitivity_->setText(deltas.isEmpty() ? QString("—") : deltas.join(" · "));
  setFieldsEnabled(true);
  snap_->setEnabled(mesh != nullptr);
  place_->setEnabled(mesh != nullptr);
  showPose(g.pose);
}

void PropertiesPanel::showPose(const Eigen::Isometry3d& pose) {
  shown_ = pose;
  updating_ = true;
  const Eigen::Vector3d t = pose.translation() * 1000.0;
  const Eigen::Vector3d e = eulerXyzDeg(pose.rotation());
  for (int k = 0; k < 3; ++k) {
    fields_[k]->setValue(t[k]);
    fields_[3 + k]->setValue(e[k]);
  }
  for (int k = 0; k < 6; ++k)
    shownValues_[k] = fields_[k]->value();  // as rounded by the field
  updating_ = false;
  matrix_->setPlainText(matrixText(pose));
}

Eigen::Isometry3d PropertiesPanel::enteredPose(int field) const {
  // Only the part that was edited comes from the (rounded) fields; the other keeps the shown
  // pose exactly, so typing a new x does not perturb the rotation by the angles' rounding.
  Eigen::Isometry3d pose = shown_;
  if (field < 3) {
    pose.translation()[field] = fields_[field]->value() / 1000.0;
    return pose;
  }
  // The inverse of eulerAngles(0, 1, 2): R = Rx(a) Ry(b) Rz(c).
  pose.linear() = (Eigen::AngleAxisd(fields_[3]->value() * kDeg, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(fields_[4]->value() * kDeg, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(fields_[5]->value() * kDeg, Eigen::Vector3d::UnitZ()))
                      .toRotationMatrix();
  return pose;
}

void PropertiesPanel::setAlignmentText(const QString& text) {
  alignment_->setText(text);
}
QString PropertiesPanel::alignmentText() const {
  return alignment_->text();
}

QString PropertiesPanel::poseText() const {
  return QString("%1, %2, %3")
      .arg(decimalText(fields_[0]->value(), 2))
      .arg(decimalText(fields_[1]->value(), 2))
      .arg(decimalText(fields_[2]->value(), 2));
}

QString PropertiesPanel::sensitivityText() const {
  return sensitivity_->text();
}

}  // namespace gts::ui
