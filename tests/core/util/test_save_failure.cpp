// No data lost: a save that fails part-way (the file-size limit reached, the disk full) leaves the
// previous file byte for byte as it was, no temporary file behind, and reports the path and the
// reason. Covers every save that goes through util/file_io: the model, BVH, the crowd export
// (avatar BVHs and paths.csv) and the model CSVs.
//
// The failure is a real one from the kernel: RLIMIT_FSIZE makes write(2) fail with EFBIG once the
// file would grow past the limit (SIGXFSZ ignored), and, when the test runs as root, a 192 KiB
// tmpfs cannot hold a second copy of a 135 KiB model (ENOSPC).
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <unistd.h>

#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <algorithm>
#include <cstring>
#include <functional>
#include <memory>

#include "crowd/export.h"
#include "crowd/simulation.h"
#include "mocap/bvh.h"
#include "model/model.h"
#include "util/file_io.h"

using namespace synergy;

namespace {

// While alive, files this process writes cannot grow beyond `bytes`.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = ::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &old_);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &r) == 0;
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    ::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  sighandler_t old_handler_;
  bool ok_ = false;
};

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The message of what `save` throws ("" if it does not throw).
std::string failure_of(const std::function<void()>& save) {
  try {
    save();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

class TestSaveFailure : public QObject {
  Q_OBJECT
  std::unique_ptr<Model> model_;
  std::unique_ptr<QTemporaryDir> dir_;

  std::string path(const std::string& name) const { return dir_->path().toStdString() + "/" + name; }

  // Saves with `good`, then again with `changed` under a 4 KiB size limit: the second save must
  // fail with "<path>: write failed: File too large" and leave the first file as it was.
  void check_failed_save(const std::string& name, const std::function<void(const std::string&)>& good,
                         const std::function<void(const std::string&)>& changed) {
    const std::string p = path(name);
    good(p);
    const std::string before = read_text_file(p);
    QVERIFY2(before.size() > 4096, "the file must be larger than the limit");
    const std::vector<std::string> listing = entries(dir_->path().toStdString());
    std::string message;
    {
      FileSizeLimit limit(4096);
      QVERIFY(limit.ok());
      message = failure_of([&] { changed(p); });
    }
    QCOMPARE(message, p + ": write failed: File too large");
    QCOMPARE(read_text_file(p), before);
    QCOMPARE(entries(dir_->path().toStdString()), listing);  // no temporary left
  }

 private Q_SLOTS:
  void initTestCase() {
    model_ = std::make_unique<Model>(load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
  }
  void init() {
    dir_ = std::make_unique<QTemporaryDir>();
    QVERIFY(dir_->isValid());
  }
  void cleanup() { dir_.reset(); }

  void modelSaveFailingMidWriteKeepsTheOldModel() {
    Model changed = *model_;
    changed.styles[0].name = "renamed";
    check_failed_save("m.synergy.json", [&](const std::string& p) { save_model(*model_, p); },
                      [&](const std::string& p) { save_model(changed, p); });
  }

  void bvhSaveFailingMidWriteKeepsTheOldClip() {
    Clip clip;
    clip.skeleton = model_->skeleton;
    clip.frame_time_s = 1.0 / 30;
    clip.resize(40);
    Clip longer = clip;
    longer.resize(80);
    check_failed_save("walk.bvh", [&](const std::string& p) { write_bvh(clip, p); },
                      [&](const std::string& p) { write_bvh(longer, p); });
    QCOMPARE(read_bvh(path("walk.bvh")).frame_count(), 40);
  }

  void csvSaveFailingMidWriteKeepsTheOldTable() {
    std::string table = "time_s,avatar,x_m\n", longer;
    for (int i = 0; i < 1000; ++i) table += std::to_string(i) + ",0,1.5\n";
    longer = table + table;
    check_failed_save("paths.csv", [&](const std::string& p) { write_file_atomic(p, table); },
                      [&](const std::string& p) { write_file_atomic(p, longer); });
  }

  void crowdExportFailingKeepsTheOldExport() {
    // synergy simulate --out: avatar BVHs and paths.csv; a failing export keeps every old file.
    const std::vector<PhaseMaps> maps = train_maps(*model_, style_mix(*model_, neutral_style(*model_)));
    Scenario s;
    s.avatars.resize(2);
    s.avatars[1].start_m = {3, 0};
    Simulation sim(*model_, s, maps);
    CrowdRecorder rec(sim, 30, 64);
    rec.record(sim);
    for (int k = 0; k < 120; ++k) {
      sim.step(1);
      rec.record(sim);
    }
    const std::string out = path("out");
    rec.write(sim, out);
    const std::string bvh0 = read_text_file(out + "/avatar_0.bvh"), csv = read_text_file(out + "/paths.csv");
    for (int k = 0; k < 120; ++k) {
      sim.step(1);
      rec.record(sim);
    }
    std::string message;
    {
      FileSizeLimit limit(4096);
      message = failure_of([&] { rec.write(sim, out); });
    }
    QCOMPARE(message, out + "/avatar_0.bvh: write failed: File too large");
    QCOMPARE(read_text_file(out + "/avatar_0.bvh"), bvh0);
    QCOMPARE(read_text_file(out + "/paths.csv"), csv);
    QCOMPARE(entries(out), (std::vector<std::string>{"avatar_0.bvh", "avatar_1.bvh", "paths.csv"}));
  }

  void fullDiskKeepsTheOldModel() {
    // A real full disk: a 192 KiB tmpfs holds one 135 KiB model but not a second copy beside it,
    // which the atomic save needs until the rename.
    if (::geteuid() != 0) QSKIP("mounting a small tmpfs needs root (the file-size-limit tests cover the same path)");
    const std::string mnt = path("tiny-disk");
    std::filesystem::create_directories(mnt);
    if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=192k") != 0)
      QSKIP(("cannot mount a tmpfs here: " + std::string(std::strerror(errno))).c_str());
    struct Unmount {
      std::string p;
      ~Unmount() { ::umount(p.c_str()); }
    } unmount{mnt};
    const std::string p = mnt + "/m.synergy.json";
    save_model(*model_, p);
    const std::string before = read_text_file(p);
    Model changed = *model_;
    changed.styles[0].name = "renamed";
    QCOMPARE(failure_of([&] { save_model(changed, p); }), p + ": write failed: No space left on device");
    QCOMPARE(read_text_file(p), before);
    QCOMPARE(entries(mnt), std::vector<std::string>{"m.synergy.json"});
  }
};

QTEST_GUILESS_MAIN(TestSaveFailure)
#include "test_save_failure.moc"
