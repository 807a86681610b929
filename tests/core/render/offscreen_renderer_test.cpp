// Offscreen renderer on an inline scene: a grey floor, a red box on a free joint, a light.
#include "core/render/offscreen_renderer.h"

#include <mujoco/mujoco.h>

#include <QtTest>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/render/png_writer.h"

namespace {

// offwidth/offheight deliberately smaller than the images: the renderer must enlarge its copy
constexpr char kScene[] = R"(
<mujoco model="render_test">
  <visual><global offwidth="64" offheight="48"/></visual>
  <worldbody>
    <light name="sun" pos="-2.4 -0.6 3" dir="0.8 0.2 -1" directional="true" castshadow="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" rgba="0.5 0.5 0.5 1"/>
    <body name="box" pos="0 0 0.3">
      <freejoint/>
      <geom type="box" size="0.2 0.2 0.2" rgba="0.9 0.1 0.1 1"/>
    </body>
  </worldbody>
</mujoco>)";

constexpr int kWidth = 160;
constexpr int kHeight = 120;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, ModelDeleter> LoadScene() {
  char error[1000] = "";
  auto vfs = std::make_unique<mjVFS>();  // 2 MB of file names: not on the stack
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "scene.xml", static_cast<int>(sizeof(kScene) - 1));
  const int i = mj_findFileVFS(vfs.get(), "scene.xml");
  std::memcpy(vfs->filedata[i], kScene, sizeof(kScene) - 1);
  std::unique_ptr<mjModel, ModelDeleter> m(
      mj_loadXML("scene.xml", vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!m) {
    throw std::runtime_error(std::string("scene: ") + error);
  }
  return m;
}

exo::RenderOptions BoxView() {
  exo::RenderOptions o;
  o.track_body = "box";
  o.azimuth_deg = 90;
  o.elevation_deg = -10;
  o.distance_m = 2.0;
  o.multisamples = 0;
  return o;
}

bool IsRed(const std::vector<uint8_t>& rgb, std::size_t px) {
  const int r = rgb[3 * px], g = rgb[3 * px + 1], b = rgb[3 * px + 2];
  return r > 80 && r > 3 * g && r > 3 * b;
}

struct RedBlob {
  std::size_t count = 0;
  double cx = 0, cy = 0;  // centroid, pixels from the top-left corner
};

RedBlob FindRed(const std::vector<uint8_t>& rgb) {
  RedBlob blob;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (IsRed(rgb, static_cast<std::size_t>(y) * kWidth + x)) {
        ++blob.count;
        blob.cx += x;
        blob.cy += y;
      }
    }
  }
  if (blob.count) {
    blob.cx /= blob.count;
    blob.cy /= blob.count;
  }
  return blob;
}

// EXO_TEST_DUMP=<dir>: write the test images there as PNG, to look at them
void Dump(const std::vector<uint8_t>& rgb, const char* name, int width = kWidth,
          int height = kHeight) {
  if (const char* dir = std::getenv("EXO_TEST_DUMP"); dir && *dir) {
    exo::WritePng(std::string(dir) + "/" + name + ".png", rgb, width, height);
  }
}

double Variance(const std::vector<uint8_t>& rgb) {
  double sum = 0, sum2 = 0;
  for (uint8_t v : rgb) {
    sum += v;
    sum2 += double(v) * v;
  }
  const double n = static_cast<double>(rgb.size());
  return sum2 / n - (sum / n) * (sum / n);
}

double RowMean(const std::vector<uint8_t>& rgb, int y) {
  double sum = 0;
  for (int i = 0; i < kWidth * 3; ++i) {
    sum += rgb[static_cast<std::size_t>(y) * kWidth * 3 + i];
  }
  return sum / (kWidth * 3);
}

}  // namespace

class OffscreenRendererTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { model_ = LoadScene(); }

  void rendersNonBlankImageWithTheBox() {
    exo::OffscreenRenderer renderer(model_.get(), kWidth, kHeight, BoxView());
    QVERIFY(renderer.model()->vis.global.offwidth >= kWidth);
    QVERIFY(renderer.model()->vis.global.offheight >= kHeight);
    const auto& rgb = renderer.RenderFromQpos(model_->qpos0);
    Dump(rgb, "box");
    QCOMPARE(rgb.size(), std::size_t{kWidth * kHeight * 3});
    const double variance = Variance(rgb);
    QVERIFY2(variance > 200, qPrintable(QString("pixel variance %1").arg(variance)));
    const RedBlob red = FindRed(rgb);
    // the box (0.4 m at 2 m) spans roughly a quarter of the image height
    QVERIFY2(red.count > kWidth * kHeight / 50,
             qPrintable(QString("red pixels %1").arg(red.count)));
    // the tracking camera looks at the box: it sits near the image centre
    QVERIFY2(std::abs(red.cx - kWidth / 2.0) < 10 && std::abs(red.cy - kHeight / 2.0) < 10,
             qPrintable(QString("red centroid %1, %2").arg(red.cx).arg(red.cy)));
  }

  void rowsAreTopDown() {
    // camera 10 degrees above the horizon: top rows see the empty sky, bottom rows the lit floor
    exo::OffscreenRenderer renderer(model_.get(), kWidth, kHeight, BoxView());
    const auto& rgb = renderer.RenderFromQpos(model_->qpos0);
    QVERIFY2(RowMean(rgb, kHeight - 1) > RowMean(rgb, 0) + 20,
             qPrintable(
                 QString("bottom %1 top %2").arg(RowMean(rgb, kHeight - 1)).arg(RowMean(rgb, 0))));
  }

  void trackingCameraFollowsTheBody() {
    std::vector<double> moved(model_->qpos0, model_->qpos0 + model_->nq);
    moved[0] += 0.6;  // slide the box sideways (x is to the right in this view)

    exo::OffscreenRenderer tracking(model_.get(), kWidth, kHeight, BoxView());
    const RedBlob before = FindRed(tracking.RenderFromQpos(model_->qpos0));
    const RedBlob after = FindRed(tracking.RenderFromQpos(moved.data()));
    QVERIFY2(std::abs(after.cx - before.cx) < 2,
             qPrintable(QString("tracked: %1 -> %2").arg(before.cx).arg(after.cx)));

    tracking.TrackBody("");  // free camera at the model centre: the box moves in the image
    const RedBlob free_before = FindRed(tracking.RenderFromQpos(model_->qpos0));
    const RedBlob free_after = FindRed(tracking.RenderFromQpos(moved.data()));
    QVERIFY2(free_after.cx - free_before.cx > 15,
             qPrintable(QString("free: %1 -> %2").arg(free_before.cx).arg(free_after.cx)));
  }

  void renderOfDataEqualsRenderOfItsQpos() {
    std::unique_ptr<mjData, DataDeleter> d(mj_makeData(model_.get()));
    d->qpos[0] = 0.3;
    d->qpos[1] = -0.2;
    d->qpos[2] = 0.5;
    exo::OffscreenRenderer renderer(model_.get(), kWidth, kHeight, BoxView());
    const std::vector<uint8_t> from_data = renderer.Render(d.get());
    const std::vector<uint8_t> from_qpos = renderer.RenderFromQpos(d->qpos);
    QVERIFY(from_data == from_qpos);
    // the caller's mjData was only read: nothing was computed into it
    QCOMPARE(d->xpos[3], 0.0);
  }

  void shadowsChangeTheImage() {
    exo::OffscreenRenderer renderer(model_.get(), kWidth, kHeight, BoxView());
    const std::vector<uint8_t> plain = renderer.RenderFromQpos(model_->qpos0);
    renderer.SetEffects(true, false);
    const std::vector<uint8_t> shadowed = renderer.RenderFromQpos(model_->qpos0);
    Dump(plain, "no_shadow");
    Dump(shadowed, "shadow");
    std::size_t darker = 0;
    for (std::size_t i = 0; i < plain.size(); i += 3) {
      if (shadowed[i] + 30 < plain[i]) {
        ++darker;
      }
    }
    QVERIFY2(darker > 50, qPrintable(QString("pixels darkened by the shadow: %1").arg(darker)));
  }

  void twoRenderersInOneThread() {
    exo::OffscreenRenderer a(model_.get(), kWidth, kHeight, BoxView());
    const std::vector<uint8_t> first = a.RenderFromQpos(model_->qpos0);
    exo::OffscreenRenderer b(model_.get(), 64, 48, BoxView());
    b.RenderFromQpos(model_->qpos0);
    QVERIFY(a.RenderFromQpos(model_->qpos0) == first);  // a re-makes its own context current
  }

  void otherThreadIsRefused() {
    exo::OffscreenRenderer renderer(model_.get(), kWidth, kHeight, BoxView());
    bool refused = false;
    std::thread other([&] {
      try {
        renderer.RenderFromQpos(model_->qpos0);
      } catch (const std::logic_error&) {
        refused = true;
      }
    });
    other.join();
    QVERIFY(refused);
  }

  void badArgumentsThrow() {
    exo::RenderOptions options = BoxView();
    options.track_body = "pelvis";
    try {
      exo::OffscreenRenderer renderer(model_.get(), kWidth, kHeight, options);
      QFAIL("unknown body accepted");
    } catch (const std::invalid_argument& e) {
      QVERIFY2(std::string(e.what()).find("pelvis") != std::string::npos, e.what());
    }
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             exo::OffscreenRenderer(model_.get(), 0, kHeight, BoxView()));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             exo::OffscreenRenderer(nullptr, kWidth, kHeight, BoxView()));
  }

 private:
  std::unique_ptr<mjModel, ModelDeleter> model_;
};

QTEST_GUILESS_MAIN(OffscreenRendererTest)
#include "offscreen_renderer_test.moc"
