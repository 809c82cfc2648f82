#include "render/cartpole_frame.h"

#include <cmath>
#include <cstdio>

namespace qpole {
namespace {

constexpr double kPoleWidth = 10.0;
constexpr double kCartWidth = 50.0;
constexpr double kCartHeight = 30.0;
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kPole{202, 152, 101};
constexpr Rgb kAxle{129, 132, 203};

}  // namespace

CartPoleGeometry GeometryOf(const CartPoleConfig& config) {
  const double world_width = config.x_threshold * 2;
  const double scale = kFrameWidth / world_width;
  return {scale, scale * (2 * config.length), 100.0, kCartHeight / 4.0};
}

Image DrawCartPoleFrame(const State& s, const CartPoleConfig& config,
                        const std::string& label) {
  const CartPoleGeometry g = GeometryOf(config);
  Image img(kFrameWidth, kFrameHeight);
  // Gymnasium draws with y up and flips the surface at the end: a point at
  // height y lands at image y' = H - y.
  auto flip = [](double x, double y) { return Point2{x, kFrameHeight - y}; };
  const double cartx = s[0] * g.scale + kFrameWidth / 2.0;
  const double carty = g.cart_y;
  const double l = -kCartWidth / 2, r = kCartWidth / 2, t = kCartHeight / 2,
               b = -kCartHeight / 2;
  img.FillConvexPolygon({flip(cartx + l, carty + b), flip(cartx + l, carty + t),
                         flip(cartx + r, carty + t), flip(cartx + r, carty + b)},
                        kBlack);
  // Pole: a rectangle rotated by -theta about the axle (pygame's
  // Vector2.rotate_rad(-theta)).
  const double pl = -kPoleWidth / 2, pr = kPoleWidth / 2,
               pt = g.pole_len - kPoleWidth / 2, pb = -kPoleWidth / 2;
  const double c = std::cos(-s[2]), sn = std::sin(-s[2]);
  std::vector<Point2> pole;
  for (const auto& [px, py] : {std::pair{pl, pb}, {pl, pt}, {pr, pt}, {pr, pb}}) {
    pole.push_back(flip(px * c - py * sn + cartx, px * sn + py * c + carty + g.axle_offset));
  }
  img.FillConvexPolygon(pole, kPole);
  // gfxdraw.filled_circle at integer pixel (int(cartx), int(carty + offset)).
  const int ax = static_cast<int>(cartx), ay = static_cast<int>(carty + g.axle_offset);
  img.FillDisc(ax + 0.5, (kFrameHeight - 1 - ay) + 0.5, kPoleWidth / 2, kAxle);
  img.HLine(0, kFrameWidth - 1, kFrameHeight - 1 - static_cast<int>(carty), kBlack);
  if (!label.empty()) img.DrawText(8, 8, label, 2, kBlack);
  return img;
}

std::string FrameLabel(int episode, int64_t step, double episode_return, int action) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "EP %d  STEP %lld  RETURN %.0f  ACTION %s", episode,
                static_cast<long long>(step), episode_return,
                action < 0 ? "-" : (action == 1 ? "R" : "L"));
  return buf;
}

}  // namespace qpole
