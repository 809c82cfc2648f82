#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "render/animation.h"
#include "render/cartpole_frame.h"
#include "render/raster.h"
#include "render/recording.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

bool IsPole(Rgb c) { return c.r == 202 && c.g == 152 && c.b == 101; }

// Mean column of the pole's pixels in image row y.
double PoleColumn(const Image& img, int y) {
  double sum = 0;
  int n = 0;
  for (int x = 0; x < img.width(); ++x) {
    if (IsPole(img.At(x, y))) {
      sum += x;
      ++n;
    }
  }
  return n ? sum / n : -1;
}

TEST(RasterTest, PolygonCoversPixelCentresInside) {
  Image img(10, 10);
  img.FillConvexPolygon({{2, 2}, {2, 5}, {6, 5}, {6, 2}}, Rgb{1, 2, 3});
  int n = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) n += img.At(x, y).r == 1;
  EXPECT_EQ(n, 4 * 3);
  EXPECT_EQ(img.At(2, 2).r, 1);
  EXPECT_EQ(img.At(6, 2).r, 255);
  EXPECT_EQ(img.At(5, 4).r, 1);
}

TEST(CartPoleFrameTest, GymnasiumGeometryAtRest) {
  CartPoleConfig config;
  Image img = DrawCartPoleFrame({0, 0, 0, 0}, config);
  ASSERT_EQ(img.width(), 600);
  ASSERT_EQ(img.height(), 400);
  // Track: image row 299 is black across the frame.
  for (int x : {0, 100, 599}) EXPECT_EQ(img.At(x, 299).r, 0) << x;
  // Cart: 50 x 30 centred on x = 300, rows 285..314.
  EXPECT_EQ(img.At(276, 310).r, 0);
  EXPECT_EQ(img.At(274, 310).r, 255);
  // Pole upright: 10 px wide around x = 300, from the axle to 125 px (scale
  // 125 px/m * 2 * 0.5 m) above it.
  EXPECT_TRUE(IsPole(img.At(297, 200)));
  EXPECT_TRUE(IsPole(img.At(300, 180)));
  EXPECT_FALSE(IsPole(img.At(294, 200)));
  EXPECT_NEAR(PoleColumn(img, 200), 299.5, 0.01);
  // Axle colour at the hinge.
  Rgb axle = img.At(300, 292);
  EXPECT_EQ(axle.r, 129);
  EXPECT_EQ(axle.b, 203);
}

TEST(CartPoleFrameTest, PoleAndCartMoveWithTheState) {
  CartPoleConfig config;
  const Image upright = DrawCartPoleFrame({0, 0, 0, 0}, config);
  const Image right = DrawCartPoleFrame({0, 0, 0.2, 0}, config);
  const Image left = DrawCartPoleFrame({0, 0, -0.2, 0}, config);
  // 100 px above the axle the pole is displaced by about 100 * sin(0.2) px.
  const int row = 292 - 100;
  EXPECT_NEAR(PoleColumn(right, row) - PoleColumn(upright, row), 100 * std::sin(0.2), 1.5);
  EXPECT_NEAR(PoleColumn(left, row) - PoleColumn(upright, row), -100 * std::sin(0.2), 1.5);
  const Image moved = DrawCartPoleFrame({1.0, 0, 0, 0}, config);
  EXPECT_EQ(moved.At(300 + 125, 310).r, 0);  // 1 m = 125 px
  EXPECT_EQ(moved.At(300, 310).r, 255);
}

TEST(CartPoleFrameTest, LabelIsDrawn) {
  CartPoleConfig config;
  const Image plain = DrawCartPoleFrame({0, 0, 0, 0}, config);
  const Image labelled = DrawCartPoleFrame({0, 0, 0, 0}, config, FrameLabel(1, 7, 7, 1));
  EXPECT_EQ(FrameLabel(1, 7, 7, 1), "EP 1  STEP 7  RETURN 7  ACTION R");
  int dark = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 400; ++x) dark += labelled.At(x, y).r == 0 && plain.At(x, y).r == 255;
  EXPECT_GT(dark, 200);
}

// Always pushes right: the pole falls to the left quickly.
class PushRight : public Policy {
 public:
  int num_actions() const override { return 2; }
  int Act(const Observation&) override { return 1; }
  void QValues(const Observation&, double* q) override { q[0] = 0, q[1] = 1; }
  std::string which() const override { return "final"; }
};

TEST(RecordingTest, EpisodesEndAndMatchTheEnv) {
  PushRight policy;
  CartPoleConfig config;
  auto eps = RecordGreedyEpisodes(policy, config, 2, 5);
  ASSERT_EQ(eps.size(), 2u);
  CartPole env(config);
  env.Reset(5);
  EXPECT_EQ(eps[0].states[0], env.state());
  for (const auto& ep : eps) {
    EXPECT_EQ(ep.states.size(), ep.actions.size() + 1);
    EXPECT_TRUE(ep.terminated);
    EXPECT_EQ(ep.returns.back(), static_cast<double>(ep.actions.size()));
  }
}

TEST(AnimationTest, WritesHtmlSvgAndRejectsUnknownFormats) {
  PushRight policy;
  CartPoleConfig config;
  auto eps = RecordGreedyEpisodes(policy, config, 1, 5);
  const fs::path dir = fs::temp_directory_path() / ("qpole_render_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  WriteAnimation(eps, config, dir / "a.html");
  const std::string html = ReadFile(dir / "a.html");
  EXPECT_NE(html.find("<canvas"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // self-contained
  WriteAnimation(eps, config, dir / "a.svg");
  const std::string svg = ReadFile(dir / "a.svg");
  EXPECT_NE(svg.find("animateTransform"), std::string::npos);
  EXPECT_NE(svg.find("EP 1  STEP 0  RETURN 0  ACTION R"), std::string::npos);
  const std::string msg = ErrorOf([&] { WriteAnimation(eps, config, dir / "a.png"); });
  ASSERT_FALSE(msg.empty()) << "no error";
  EXPECT_NE(msg.find(".gif, .mp4, .html or .svg"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "a.png"));
  if (!FindOnPath("ffmpeg").empty()) {
    WriteAnimation(eps, config, dir / "a.gif");
    EXPECT_EQ(ReadFile(dir / "a.gif").substr(0, 6), "GIF89a");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace qpole
