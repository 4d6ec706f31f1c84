#include "data_panel.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <QCheckBox>
#include <QComboBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "clip_preview.h"
#include "mocap/style_label.h"
#include "synergy/trials.h"
#include "synergy/vaf.h"
#include "synthesis/evaluate.h"
#include "synthesis/synthesis.h"
#include "util/error.h"

namespace synergy {

namespace {

// Each style of `model` named in `roles` takes the role of its first clip there; with `only`
// non-empty, only the styles it names (the ones just added).
void apply_roles(Model& model, const std::vector<std::pair<std::string, StyleRole>>& roles,
                 const std::vector<std::string>& only) {
  for (StyleModel& st : model.styles) {
    if (!only.empty() && std::find(only.begin(), only.end(), st.name) == only.end()) continue;
    for (const auto& [name, role] : roles)
      if (name == st.name) {
        st.role = role;
        break;
      }
  }
}

}  // namespace

DataPanel::DataPanel(QWidget* parent) : QWidget(parent) {
  setAcceptDrops(true);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("Capture files (BVH, ASF/AMC). Drop files here; labels are editable: "
                                  "clips with the same label are averaged into one style. Role: which "
                                  "styles crowds turn with."),
                               this));
  layout->itemAt(0)->widget()->setProperty("wordWrap", true);
  table_ = new QTableWidget(0, 3, this);
  table_->setHorizontalHeaderLabels({tr("File"), tr("Style label"), tr("Role")});
  table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(2, QHeaderView::ResizeToContents);
  table_->horizontalHeaderItem(2)->setToolTip(
      tr("What the style is for in a crowd: a straight walk, or a curved walk the avatars morph toward to turn "
         "left or right (without both, they turn by pivoting on the stance foot; synergy learn --role)"));
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  // Five files in view at any window size (the preview below takes the rest; the tab scrolls).
  table_->setMinimumHeight(table_->horizontalHeader()->sizeHint().height() +
                           5 * table_->verticalHeader()->defaultSectionSize() + 2 * table_->frameWidth());
  preview_ = new ClipPreview(this);
  auto* split = new QSplitter(Qt::Vertical, this);
  split->addWidget(table_);
  split->addWidget(preview_);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 2);
  layout->addWidget(split, 1);

  auto* row = new QHBoxLayout;
  add_ = new QPushButton(tr("Add files…"), this);
  remove_ = new QPushButton(tr("Remove"), this);
  row->addWidget(add_);
  row->addWidget(remove_);
  row->addStretch(1);
  layout->addLayout(row);
  // The learning options on a row of their own: on one row with the file buttons they widened
  // the panel past what a 1280-pixel window leaves it.
  row = new QHBoxLayout;
  row->addWidget(new QLabel(tr("sources"), this));
  sources_ = new QSpinBox(this);
  sources_->setRange(1, 8);
  sources_->setValue(3);
  sources_->setToolTip(tr("Number of source signals J of the anechoic mixture (the paper uses 3)"));
  row->addWidget(sources_);
  balance_ = new QCheckBox(tr("balance styles"), this);
  balance_->setObjectName(QStringLiteral("balance_styles"));
  balance_->setToolTip(tr("Every style counts equally in the fit (each scaled to the same variance), so "
                          "styles of small movements fit as well as large ones (synergy learn "
                          "--balance-styles)"));
  row->addWidget(balance_);
  row->addStretch(1);
  layout->addLayout(row);
  // and the actions on a third: the panel fits a side dock of a 1024-pixel window.
  row = new QHBoxLayout;
  learn_ = new QPushButton(tr("Learn"), this);
  learn_->setObjectName(QStringLiteral("learn"));
  add_to_model_ = new QPushButton(tr("Add to model"), this);
  add_to_model_->setObjectName(QStringLiteral("add_to_model"));
  add_to_model_->setToolTip(
      tr("Fit the listed clips as new styles on the open model's sources and delays, "
         "without relearning them; a style of the same name is replaced (synergy "
         "learn --onto)"));
  add_to_model_->setEnabled(false);
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setEnabled(false);
  row->addWidget(learn_);
  row->addWidget(add_to_model_);
  row->addWidget(cancel_);
  row->addStretch(1);
  layout->addLayout(row);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  layout->addWidget(progress_);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);

  connect(add_, &QPushButton::clicked, this, &DataPanel::addWithDialog);
  connect(remove_, &QPushButton::clicked, this, [this] {
    const auto rows = table_->selectionModel()->selectedRows();
    std::vector<int> indices;
    for (const QModelIndex& i : rows) indices.push_back(i.row());
    std::sort(indices.rbegin(), indices.rend());
    for (int r : indices) table_->removeRow(r);
  });
  connect(table_, &QTableWidget::currentCellChanged, this, [this](int row) { preview(row); });
  connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (item->column() != 1) return;
    auto* box = qobject_cast<QComboBox*>(table_->cellWidget(item->row(), 2));
    if (box && !box->property("chosen").toBool())
      box->setCurrentText(QString::fromLatin1(role_name(default_role(item->text().trimmed().toStdString()))));
  });
  connect(learn_, &QPushButton::clicked, this, &DataPanel::learn);
  connect(add_to_model_, &QPushButton::clicked, this, &DataPanel::addToModel);
  connect(cancel_, &QPushButton::clicked, this, &DataPanel::cancel);
  connect(&watcher_, &QFutureWatcher<Outcome>::finished, this, &DataPanel::finished);
}

DataPanel::~DataPanel() {
  cancel();
  waitForLearning();
}

void DataPanel::addFiles(const QStringList& paths) {
  const QStringList present = files();
  for (const QString& path : paths) {
    const QString absolute = QFileInfo(path).absoluteFilePath();
    if (present.contains(absolute)) continue;
    const int r = table_->rowCount();
    table_->insertRow(r);
    auto* file = new QTableWidgetItem(QFileInfo(path).fileName());
    file->setData(Qt::UserRole, absolute);
    file->setToolTip(absolute);
    file->setFlags(file->flags() & ~Qt::ItemIsEditable);
    table_->setItem(r, 0, file);
    const std::string label = style_label_from_path(absolute.toStdString()).label;
    table_->setItem(r, 1, new QTableWidgetItem(QString::fromStdString(label)));
    auto* role = new QComboBox(table_);
    for (StyleRole k : {StyleRole::straight, StyleRole::turn_left, StyleRole::turn_right})
      role->addItem(QString::fromLatin1(role_name(k)));
    role->setCurrentText(QString::fromLatin1(role_name(default_role(label))));
    // Until the user picks a role, it follows the label (a clip relabelled turn-left turns left).
    connect(role, &QComboBox::activated, role, [role] { role->setProperty("chosen", true); });
    table_->setCellWidget(r, 2, role);
  }
}

QStringList DataPanel::roles() const {
  QStringList out;
  for (int r = 0; r < table_->rowCount(); ++r) {
    const auto* box = qobject_cast<const QComboBox*>(table_->cellWidget(r, 2));
    out << (box ? box->currentText() : QString::fromLatin1(role_name(StyleRole::straight)));
  }
  return out;
}

bool DataPanel::setRole(int row, const QString& role) {
  auto* box = row >= 0 && row < table_->rowCount() ? qobject_cast<QComboBox*>(table_->cellWidget(row, 2)) : nullptr;
  const int k = box ? box->findText(role) : -1;
  if (k < 0) return false;
  box->setCurrentIndex(k);
  box->setProperty("chosen", true);
  return true;
}

std::vector<std::pair<std::string, StyleRole>> DataPanel::listedRoles() const {
  std::vector<std::pair<std::string, StyleRole>> out;
  const QStringList paths = files(), names = labels(), kinds = roles();
  for (int r = 0; r < paths.size(); ++r) {
    std::string name = names[r].toStdString();
    if (name.empty()) name = style_label_from_path(paths[r].toStdString()).label;
    StyleRole role = StyleRole::straight;
    role_from_name(kinds[r].toStdString(), role);
    out.emplace_back(std::move(name), role);
  }
  return out;
}

void DataPanel::clearFiles() { table_->setRowCount(0); }

void DataPanel::setModel(std::shared_ptr<const Model> model) {
  model_ = std::move(model);
  add_to_model_->setEnabled(model_ && !learning());
  if (table_->currentRow() >= 0) preview(table_->currentRow());
}

void DataPanel::preview(int row) {
  if (row < 0 || row >= table_->rowCount()) return;
  if (!model_) {
    preview_->clear(tr("No model yet."));
    return;
  }
  const QString path = table_->item(row, 0)->data(Qt::UserRole).toString();
  const QString label = table_->item(row, 1)->text().trimmed();
  try {
    // The clip's averaged cycle in the model's signals; beside it the model's synergies fitted
    // to it, and, if the model has a style of the clip's label, how that style explains it.
    const ClipComparison c = compare_clip(*model_, path.toStdString(), label.toStdString());
    preview_->show(model_, c.cycle, c.fit);
  } catch (const std::exception& e) {
    const QString why = QString::fromStdString(e.what());
    preview_->clear(tr("Cannot compare %1 with the model: %2").arg(QFileInfo(path).fileName(), why));
    Q_EMIT failed(why);  // shown as an error
  }
}

QStringList DataPanel::files() const {
  QStringList out;
  for (int r = 0; r < table_->rowCount(); ++r) out << table_->item(r, 0)->data(Qt::UserRole).toString();
  return out;
}

QStringList DataPanel::labels() const {
  QStringList out;
  for (int r = 0; r < table_->rowCount(); ++r) out << table_->item(r, 1)->text().trimmed();
  return out;
}

void DataPanel::setSourceCount(int sources) { sources_->setValue(sources); }

void DataPanel::addWithDialog() {
  const QStringList paths = QFileDialog::getOpenFileNames(
      this, tr("Add capture files"), QString(),
      tr("Motion capture (*.bvh *.amc);;BVH (*.bvh);;ASF/AMC motion (*.amc);;All files (*)"));
  addFiles(paths);
}

void DataPanel::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void DataPanel::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  addFiles(paths);
  event->acceptProposedAction();
}

void DataPanel::setProgress(double fraction) {
  progress_->setValue(static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 1000));
}

LearnOptions DataPanel::listedOptions(std::vector<std::string>& files) const {
  LearnOptions options;
  options.parameters.sources = sources_->value();
  options.parameters.balance_styles = balance_->isChecked();
  for (const QString& p : this->files()) files.push_back(p.toStdString());
  for (const QString& l : labels()) options.labels.push_back(l.toStdString());
  return options;
}

void DataPanel::learn() {
  if (learning()) return;
  std::vector<std::string> files;
  const LearnOptions options = listedOptions(files);
  if (files.empty()) {
    status_->setText(tr("Add capture files first."));
    Q_EMIT failed(tr("Learn: no capture files listed"));
    return;
  }
  start(
      [files, options, roles = listedRoles()](const Progress& progress) {
        LearnResult r = learn_from_files(files, options, progress);
        apply_roles(r.model, roles, {});
        Outcome out;
        out.model = std::make_shared<const Model>(std::move(r.model));
        out.clips = std::move(r.clips);
        return out;
      },
      tr("Learning from %n file(s)…", nullptr, static_cast<int>(files.size())));
}

void DataPanel::addToModel() {
  if (learning()) return;
  std::vector<std::string> files;
  const LearnOptions options = listedOptions(files);
  if (!model_) {
    Q_EMIT failed(tr("Add to model: no model open"));
    return;
  }
  if (files.empty()) {
    status_->setText(tr("Add capture files first."));
    Q_EMIT failed(tr("Add to model: no capture files listed"));
    return;
  }
  start(
      [files, options, model = model_, roles = listedRoles()](const Progress& progress) {
        OntoResult r = learn_onto(*model, files, options, /*replace=*/true, progress);
        apply_roles(r.model, roles, r.styles);
        Outcome out;
        out.model = std::make_shared<const Model>(std::move(r.model));
        out.clips = std::move(r.clips);
        out.onto = true;
        out.styles = std::move(r.styles);
        out.replaced = std::move(r.replaced);
        return out;
      },
      tr("Fitting %n file(s) onto the model…", nullptr, static_cast<int>(files.size())));
}

void DataPanel::start(std::function<Outcome(const Progress&)> job, const QString& what) {
  cancel_flag_ = std::make_shared<std::atomic<bool>>(false);
  auto flag = cancel_flag_;
  DataPanel* self = this;  // outlives the job: the destructor cancels and waits
  learn_->setEnabled(false);
  add_to_model_->setEnabled(false);
  cancel_->setEnabled(true);
  setProgress(0);
  status_->setText(what);
  watcher_.setFuture(QtConcurrent::run([job = std::move(job), flag, self]() -> Outcome {
    try {
      auto progress = [flag, self](double fraction) {
        QMetaObject::invokeMethod(self, [self, fraction] { self->setProgress(fraction); },
                                  Qt::QueuedConnection);
        return !flag->load();
      };
      return job(progress);
    } catch (const Cancelled&) {
      Outcome out;
      out.cancelled = true;
      return out;
    } catch (const std::exception& e) {
      Outcome out;
      out.error = QString::fromStdString(e.what());
      return out;
    }
  }));
}

void DataPanel::cancel() {
  if (cancel_flag_) cancel_flag_->store(true);
}

void DataPanel::waitForLearning() { watcher_.waitForFinished(); }

void DataPanel::finished() {
  learn_->setEnabled(true);
  add_to_model_->setEnabled(model_ != nullptr);
  cancel_->setEnabled(false);
  const Outcome out = watcher_.result();
  if (out.cancelled) {
    setProgress(0);
    status_->setText(out.onto ? tr("Adding to the model cancelled.") : tr("Learning cancelled."));
    Q_EMIT message(out.onto ? tr("Adding to the model cancelled") : tr("Learning cancelled"));
    return;
  }
  if (!out.model) {
    status_->setText(out.error);
    Q_EMIT failed(out.error);
    return;
  }
  setProgress(1);
  int skipped = 0;
  for (const ClipUse& c : out.clips)
    if (!c.used()) {
      ++skipped;
      Q_EMIT message(tr("Skipped %1: %2")
                         .arg(QFileInfo(QString::fromStdString(c.path)).fileName(),
                              QString::fromStdString(c.skipped_because)));
    }
  const QString skipped_text =
      skipped ? tr(" %n clip(s) skipped (see Messages).", nullptr, skipped) : QString();
  if (out.onto) {
    QStringList fitted;
    for (const std::string& name : out.styles) {
      const StyleModel& st = out.model->styles[static_cast<size_t>(out.model->find_style(name))];
      const bool replaced =
          std::find(out.replaced.begin(), out.replaced.end(), name) != out.replaced.end();
      fitted << tr("%1 VAF %2").arg(QString::fromStdString(name)).arg(st.vaf, 0, 'f', 4);
      Q_EMIT message(replaced ? tr("Style %1 replaced by the fit of its new clips: VAF %2")
                                    .arg(QString::fromStdString(name))
                                    .arg(st.vaf, 0, 'f', 4)
                              : tr("Style %1 added: VAF %2")
                                    .arg(QString::fromStdString(name))
                                    .arg(st.vaf, 0, 'f', 4));
    }
    status_->setText(tr("Added %n style(s) on the model's sources and delays: %1.", nullptr,
                        static_cast<int>(out.styles.size()))
                         .arg(fitted.join(QStringLiteral(", "))) +
                     skipped_text);
    Q_EMIT added(out.model, static_cast<int>(out.styles.size()));
    return;
  }
  QString harmonics;
  if (!out.model->source_harmonics.empty()) {
    QStringList kept;
    for (int h : out.model->source_harmonics) kept << QString::number(h);
    harmonics = tr(" Sources kept to %1 harmonics (VAF %2 before the limit).")
                    .arg(kept.join(QStringLiteral(", ")))
                    .arg(out.model->vaf_unlimited, 0, 'f', 4);
  }
  status_->setText(tr("Learned %1 styles, %2 sources: VAF %3 (%4 iterations).")
                       .arg(out.model->styles.size())
                       .arg(out.model->source_count())
                       .arg(out.model->vaf, 0, 'f', 4)
                       .arg(out.model->iterations) +
                   harmonics + skipped_text);
  Q_EMIT learned(out.model);
}

}  // namespace synergy
