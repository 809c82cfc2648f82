#include "render/animation.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/error.h"
#include "core/io.h"
#include "render/cartpole_frame.h"

namespace qpole {
namespace fs = std::filesystem;
namespace {

// A coordinate of the page's drawing, kept short: six significant digits
// are far below a pixel (not data to read back: no round trip needed).
std::string Compact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// {"scale":..,"pole":..,"eps":[{"x":[..],"th":[..],"a":[..],"r":[..]}]}
std::string EpisodesJson(const std::vector<RecordedEpisode>& episodes,
                         const CartPoleConfig& env) {
  const CartPoleGeometry g = GeometryOf(env);
  std::ostringstream o;
  o << "{\"scale\":" << Compact(g.scale) << ",\"pole\":" << Compact(g.pole_len) << ",\"eps\":[";
  for (size_t e = 0; e < episodes.size(); ++e) {
    const RecordedEpisode& ep = episodes[e];
    o << (e ? "," : "") << "{\"x\":[";
    for (size_t t = 0; t < ep.states.size(); ++t) o << (t ? "," : "") << Compact(ep.states[t][0]);
    o << "],\"th\":[";
    for (size_t t = 0; t < ep.states.size(); ++t) o << (t ? "," : "") << Compact(ep.states[t][2]);
    o << "],\"a\":[";
    for (size_t t = 0; t < ep.actions.size(); ++t) o << (t ? "," : "") << ep.actions[t];
    o << "],\"r\":[";
    for (size_t t = 0; t < ep.returns.size(); ++t) o << (t ? "," : "") << Compact(ep.returns[t]);
    o << "]}";
  }
  o << "]}";
  return o.str();
}

// Frame i of the whole animation: episode e, step t.
struct FrameRef {
  int episode;
  size_t step;
};
std::vector<FrameRef> AllFrames(const std::vector<RecordedEpisode>& episodes) {
  std::vector<FrameRef> f;
  for (size_t e = 0; e < episodes.size(); ++e) {
    for (size_t t = 0; t < episodes[e].states.size(); ++t) f.push_back({static_cast<int>(e), t});
  }
  return f;
}

std::string LabelOf(const RecordedEpisode& ep, int e, size_t t) {
  const double ret = t == 0 ? 0.0 : ep.returns[t - 1];
  const int action = t < ep.actions.size() ? ep.actions[t] : -1;
  return FrameLabel(e + 1, static_cast<int64_t>(t), ret, action);
}

void EncodeWithFfmpeg(const std::vector<RecordedEpisode>& episodes, const CartPoleConfig& env,
                      const fs::path& out, const std::string& format, int fps) {
  const fs::path ffmpeg = FindOnPath("ffmpeg");
  if (ffmpeg.empty()) {
    throw Error("qpole render: --out " + out.string() + " needs ffmpeg to encode ." + format +
                ", and ffmpeg is not on PATH; install Debian's ffmpeg (scripts/deps.sh) or "
                "write .html or .svg instead");
  }
  const fs::path tmp = out.parent_path() / ("." + out.filename().string() + ".tmp");
  std::string codec = format == "gif"
      ? "-filter_complex \"[0:v]split[a][b];[a]palettegen=max_colors=32[p];[b][p]paletteuse\" -f gif"
      : "-c:v libx264 -pix_fmt yuv420p -f mp4";
  std::string cmd = "'" + ffmpeg.string() + "' -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " +
                    std::to_string(kFrameWidth) + "x" + std::to_string(kFrameHeight) + " -r " +
                    std::to_string(fps) + " -i - " + codec + " '" + tmp.string() + "'";
  FILE* pipe = popen(cmd.c_str(), "w");
  if (!pipe) throw Error("qpole render: cannot start ffmpeg (" + cmd + ")");
  bool write_ok = true;
  for (const FrameRef& f : AllFrames(episodes)) {
    const RecordedEpisode& ep = episodes[f.episode];
    const Image img = DrawCartPoleFrame(ep.states[f.step], env, LabelOf(ep, f.episode, f.step));
    if (std::fwrite(img.pixels().data(), 1, img.pixels().size(), pipe) != img.pixels().size()) {
      write_ok = false;
      break;
    }
  }
  const int status = pclose(pipe);
  if (!write_ok || status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw Error("qpole render: ffmpeg failed to write " + out.string() + " (command: " + cmd + ")");
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("qpole render: cannot rename the encoded file to " + out.string());
  }
}

// The browser-side drawing: the same geometry as DrawCartPoleFrame.
constexpr const char* kPlayerJs = R"JS(
(function(){
var D=__DATA__,fps=__FPS__,cv=document.getElementById('__ID__-canvas'),
    btn=document.getElementById('__ID__-play'),cx=cv.getContext('2d'),
    fr=[],i=0,playing=true,timer=null;
D.eps.forEach(function(ep,e){for(var t=0;t<ep.x.length;t++)fr.push([e,t]);});
function draw(){
  var e=fr[i][0],t=fr[i][1],ep=D.eps[e],H=400,W=600;
  cx.fillStyle='#fff';cx.fillRect(0,0,W,H);
  var x=ep.x[t]*D.scale+W/2,y=H-100;
  cx.fillStyle='#000';cx.fillRect(x-25,y-15,50,30);cx.fillRect(0,y-1,W,1);
  cx.save();cx.translate(x,y-7.5);cx.rotate(ep.th[t]);
  cx.fillStyle='rgb(202,152,101)';cx.fillRect(-5,-(D.pole-5),10,D.pole);cx.restore();
  cx.fillStyle='rgb(129,132,203)';cx.beginPath();cx.arc(x,y-7.5,5,0,2*Math.PI);cx.fill();
  var a=t<ep.a.length?(ep.a[t]?'right':'left'):'-',r=t?ep.r[t-1]:0;
  cx.fillStyle='#000';cx.font='16px monospace';
  cx.fillText('episode '+(e+1)+'  step '+t+'  return '+r+'  action '+a,8,20);
  cv.setAttribute('data-frame',String(i));
}
function tick(){i=(i+1)%fr.length;draw();}
function play(on){playing=on;btn.textContent=on?'pause':'play';
  if(timer){clearInterval(timer);timer=null;} if(on)timer=setInterval(tick,1000/fps);}
btn.onclick=function(){play(!playing);};
draw();play(true);
})();
)JS";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) {
    s.replace(p, from.size(), to);
  }
  return s;
}

}  // namespace

fs::path FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / program;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

std::string HtmlAnimationFragment(const std::vector<RecordedEpisode>& episodes,
                                  const CartPoleConfig& env, const std::string& id,
                                  const AnimationOptions& options) {
  QPOLE_CHECK(!episodes.empty());
  std::string js = Replace(kPlayerJs, "__DATA__", EpisodesJson(episodes, env));
  js = Replace(js, "__FPS__", std::to_string(options.fps));
  js = Replace(js, "__ID__", id);
  return "<div class=\"qpole-animation\" id=\"" + id + "\">\n<canvas id=\"" + id +
         "-canvas\" width=\"600\" height=\"400\" style=\"border:1px solid #ccc\"></canvas><br>\n"
         "<button id=\"" + id + "-play\" type=\"button\">pause</button>\n<script>" + js +
         "</script>\n</div>\n";
}

std::string SvgAnimation(const std::vector<RecordedEpisode>& episodes, const CartPoleConfig& env,
                         const AnimationOptions& options) {
  QPOLE_CHECK(!episodes.empty());
  const CartPoleGeometry g = GeometryOf(env);
  const std::vector<FrameRef> frames = AllFrames(episodes);
  const double dur = static_cast<double>(frames.size()) / options.fps;
  std::string cart, pole;
  for (size_t i = 0; i < frames.size(); ++i) {
    const State& s = episodes[frames[i].episode].states[frames[i].step];
    cart += (i ? ";" : "") + Compact(s[0] * g.scale) + " 0";
    pole += (i ? ";" : "") + Compact(s[2] * 180.0 / 3.141592653589793);
  }
  std::ostringstream o;
  const std::string anim = "dur=\"" + Compact(dur) + "s\" repeatCount=\"indefinite\" calcMode=\"discrete\"";
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"600\" height=\"400\" viewBox=\"0 0 600 400\">\n"
    << "<rect width=\"600\" height=\"400\" fill=\"#fff\"/>\n"
    << "<rect x=\"0\" y=\"299.5\" width=\"600\" height=\"1\" fill=\"#000\"/>\n"
    << "<g>\n<animateTransform attributeName=\"transform\" type=\"translate\" " << anim
    << " values=\"" << cart << "\"/>\n"
    << "<rect x=\"275\" y=\"285\" width=\"50\" height=\"30\" fill=\"#000\"/>\n"
    << "<g transform=\"translate(300 292.5)\"><g>\n<animateTransform attributeName=\"transform\" "
       "type=\"rotate\" " << anim << " values=\"" << pole << "\"/>\n"
    << "<rect x=\"-5\" y=\"" << Compact(-(g.pole_len - 5)) << "\" width=\"10\" height=\""
    << Compact(g.pole_len) << "\" fill=\"rgb(202,152,101)\"/></g>\n"
    << "<circle r=\"5\" fill=\"rgb(129,132,203)\"/></g>\n</g>\n";
  // One label per frame, visible during its own frame only.
  const double n = static_cast<double>(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const RecordedEpisode& ep = episodes[frames[i].episode];
    const std::string label = LabelOf(ep, frames[i].episode, frames[i].step);
    const std::string k0 = Compact(i / n), k1 = Compact((i + 1) / n);
    std::string values = "hidden;visible;hidden", times = "0;" + k0 + ";" + k1;
    if (i == 0) {
      values = "visible;hidden";
      times = "0;" + k1;
    } else if (i + 1 == frames.size()) {
      values = "hidden;visible";
      times = "0;" + k0;
    }
    o << "<text x=\"8\" y=\"22\" font-family=\"monospace\" font-size=\"16\" visibility=\"hidden\">"
      << label << "<animate attributeName=\"visibility\" " << anim << " values=\"" << values
      << "\" keyTimes=\"" << times << "\"/></text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

void WriteAnimation(const std::vector<RecordedEpisode>& episodes, const CartPoleConfig& env,
                    const fs::path& out, const AnimationOptions& options) {
  if (options.fps < 1 || options.fps > 1000) {
    throw Error("fps = " + std::to_string(options.fps) + ", must be in [1, 1000]");
  }
  std::string ext = out.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".gif" || ext == ".mp4") {
    EncodeWithFfmpeg(episodes, env, out, ext.substr(1), options.fps);
  } else if (ext == ".html") {
    WriteFileAtomic(out, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>qpole: " +
                             out.stem().string() + "</title></head><body>\n" +
                             HtmlAnimationFragment(episodes, env, "qpole", options) +
                             "</body></html>\n");
  } else if (ext == ".svg") {
    WriteFileAtomic(out, SvgAnimation(episodes, env, options));
  } else {
    throw Error("--out " + out.string() + ": extension '" + ext +
                "' is not an animation format; use .gif, .mp4, .html or .svg");
  }
}

}  // namespace qpole
