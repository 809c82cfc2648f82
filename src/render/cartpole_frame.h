// One CartPole frame as Gymnasium 1.4.0's render() draws it
// (gymnasium/envs/classic_control/cartpole.py): 600 x 400, white background,
// the track as a black line 100 px above the bottom, a 50 x 30 black cart,
// a 10 px wide pole of length scale * 2 * length in (202, 152, 101) hinged
// 7.5 px above the cart's centre line, and a (129, 132, 203) axle of radius 5;
// scale = 600 / (2 * x_threshold) pixels per metre. Solid fills without
// anti-aliasing, so edges may differ from pygame's by a pixel.
#ifndef QPOLE_RENDER_CARTPOLE_FRAME_H_
#define QPOLE_RENDER_CARTPOLE_FRAME_H_

#include <string>

#include "env/cartpole.h"
#include "render/raster.h"

namespace qpole {

constexpr int kFrameWidth = 600;
constexpr int kFrameHeight = 400;

// Draws `state` (x, x_dot, theta, theta_dot); when `label` is not empty it is
// written in the top-left corner (e.g. "STEP 12  RETURN 12  ACTION R").
Image DrawCartPoleFrame(const State& state, const CartPoleConfig& config,
                        const std::string& label = "");

// The label qpole render puts on each frame.
std::string FrameLabel(int episode, int64_t step, double episode_return, int action);

// Geometry shared with the HTML/SVG animations, in Gymnasium's units
// (pixels, y up from the bottom of the frame).
struct CartPoleGeometry {
  double scale;       // pixels per metre
  double pole_len;    // pixels
  double cart_y;      // top of cart line (the track), 100
  double axle_offset; // 7.5
};
CartPoleGeometry GeometryOf(const CartPoleConfig& config);

}  // namespace qpole

#endif  // QPOLE_RENDER_CARTPOLE_FRAME_H_
