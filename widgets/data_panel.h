// The Data panel: capture files (BVH, ASF/AMC) with their editable style labels and roles
// (straight, turn-left, turn-right: what the style is for in a crowd, model.h StyleRole), added by
// dialog or drag and drop, and "Learn", which runs the whole learning (load, analyse, demix,
// baselines) in a background thread with progress and cancel while the window stays responsive;
// "Add to model" fits the clips as new styles on the open model's sources and delays
// (learn_onto, synergy learn --onto) the same way. Clips without a usable gait cycle are
// skipped, each named with its reason in message().
#pragma once

#include <QFutureWatcher>
#include <QWidget>
#include <atomic>
#include <functional>
#include <memory>

#include "model/model.h"
#include "synergy/learn.h"

class QCheckBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace synergy {

class ClipPreview;

class DataPanel : public QWidget {
  Q_OBJECT
 public:
  explicit DataPanel(QWidget* parent = nullptr);
  ~DataPanel() override;

  // Adds files (duplicates are ignored); labels come from the file names (editable).
  void addFiles(const QStringList& paths);
  void clearFiles();
  QStringList files() const;
  QStringList labels() const;
  // Each listed clip's role ("straight", "turn-left", "turn-right"); its style gets the role of
  // its first clip. setRole changes row `row`'s (false for a row or role that does not exist).
  QStringList roles() const;
  bool setRole(int row, const QString& role);
  void setSourceCount(int sources);

  // Starts learning from the listed files (no-op while one runs). Emits learned() or failed().
  void learn();
  // Starts fitting the listed files as new styles of the model (setModel's) on its sources and
  // delays; a style of the same name is replaced, and message() says so. No-op while a job
  // runs. Emits added() or failed().
  void addToModel();
  void cancel();
  bool learning() const { return watcher_.isRunning(); }
  // Waits for a running learn to finish (tests and shutdown).
  void waitForLearning();

  // The model the selected clip is compared with in 3D (the one the studio shows).
  void setModel(std::shared_ptr<const Model> model);
  // Shows row `row`'s clip beside the model's reconstruction of its style.
  void preview(int row);
  ClipPreview* clipPreview() const { return preview_; }

 Q_SIGNALS:
  void learned(std::shared_ptr<const Model> model);
  void added(std::shared_ptr<const Model> model, int new_styles);
  void failed(const QString& message);  // learning failed, or a clip could not be previewed
  void message(const QString& text);

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void addWithDialog();
  void finished();
  struct Outcome {
    std::shared_ptr<const Model> model;
    std::vector<ClipUse> clips;
    bool onto = false;                          // from addToModel
    std::vector<std::string> styles, replaced;  // addToModel's
    QString error;
    bool cancelled = false;
  };
  // Runs `job` in the background with progress and cancel; `what` is the status line meanwhile.
  void start(std::function<Outcome(const Progress&)> job, const QString& what);
  LearnOptions listedOptions(std::vector<std::string>& files) const;
  // The listed clips' style names (their labels, else the file name's) with their roles.
  std::vector<std::pair<std::string, StyleRole>> listedRoles() const;
  void setProgress(double fraction);

  QTableWidget* table_;
  QPushButton* add_;
  QPushButton* remove_;
  QPushButton* learn_;
  QPushButton* add_to_model_;
  QPushButton* cancel_;
  QSpinBox* sources_;
  QCheckBox* balance_;
  QProgressBar* progress_;
  QLabel* status_;
  ClipPreview* preview_;
  std::shared_ptr<const Model> model_;
  QFutureWatcher<Outcome> watcher_;
  std::shared_ptr<std::atomic<bool>> cancel_flag_;
};

}  // namespace synergy
