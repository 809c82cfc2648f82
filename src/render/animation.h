// Animations of recorded CartPole episodes (render/recording.h): animated GIF
// or MP4 (frames drawn by render/cartpole_frame.h, encoded by ffmpeg), or a
// self-contained HTML page or SVG (the recorded states drawn by the browser).
// Every frame shows the episode, step, return so far and the action taken.
#ifndef QPOLE_RENDER_ANIMATION_H_
#define QPOLE_RENDER_ANIMATION_H_

#include <filesystem>
#include <string>
#include <vector>

#include "render/recording.h"

namespace qpole {

struct AnimationOptions {
  int fps = 50;  // frames per second (CartPole's tau = 0.02 s: real time)
};

// Writes `episodes` to `out`, the format chosen by its extension: .gif,
// .mp4 (needs ffmpeg on PATH), .html or .svg. Written atomically (a
// temporary file renamed). Throws Error for another extension (naming it and
// the allowed ones), a missing ffmpeg, ffmpeg failing, or I/O errors.
void WriteAnimation(const std::vector<RecordedEpisode>& episodes,
                    const CartPoleConfig& env, const std::filesystem::path& out,
                    const AnimationOptions& options = {});

// An HTML fragment (a 600 x 400 canvas, a play/pause button and an inline
// script, no external files) that plays the episodes in Gymnasium's
// geometry, starting at once and looping. `id` must be unique in the page
// (letters, digits, '_').
std::string HtmlAnimationFragment(const std::vector<RecordedEpisode>& episodes,
                                  const CartPoleConfig& env, const std::string& id,
                                  const AnimationOptions& options = {});

// A standalone SVG document animating the episodes with SMIL (plays in a
// browser, also inside <img>).
std::string SvgAnimation(const std::vector<RecordedEpisode>& episodes,
                         const CartPoleConfig& env,
                         const AnimationOptions& options = {});

// The full path of `program` found on PATH, or empty.
std::filesystem::path FindOnPath(const std::string& program);

}  // namespace qpole

#endif  // QPOLE_RENDER_ANIMATION_H_
