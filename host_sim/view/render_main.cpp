// gcmsc-render RUN_DIR [--out FILE.mp4] [--size WxH] [--hold S] [--frames N] [--still FILE.ppm]
// The video of a finished run: reads RUN_DIR/scene.xml and RUN_DIR/states.csv (gcmsc-sim
// --states), draws every row offscreen (EGL surfaceless, Mesa llvmpipe) and pipes the frames to
// ffmpeg (H.264, yuv420p, the rows' frame rate). Never part of a run: it reads logged states.
// Exit status: 0 written, 2 bad arguments or input files, 3 EGL/MuJoCo/ffmpeg failed.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "host_sim/view/offscreen.hpp"
#include "host_sim/view/sim_view.hpp"
#include "host_sim/view/states_csv.hpp"

namespace {

void help() {
  std::printf(
      "usage: gcmsc-render RUN_DIR [--out FILE.mp4] [--size WxH] [--hold S] [--frames N]\n"
      "                    [--still FILE.ppm]\n"
      "\n"
      "Renders the video of a run from RUN_DIR/scene.xml and RUN_DIR/states.csv (written by\n"
      "gcmsc-sim --states): MuJoCo offscreen through EGL (surfaceless Mesa), encoded by ffmpeg.\n"
      "  --out FILE.mp4   the video (default RUN_DIR/video.mp4; H.264, yuv420p)\n"
      "  --size WxH       picture size in pixels (default 640x480)\n"
      "  --hold S         show the final state S seconds longer (default 1)\n"
      "  --frames N       render only the first N rows (a short check)\n"
      "  --still FILE     also write the last rendered frame as a binary PPM (P6) picture\n"
      "  --no-video       render without ffmpeg (with --still)\n"
      "The frame rate is the rows' (states.csv is sampled at gcmsc-sim --states-fps).\n"
      "Exit status: 0 written, 2 bad arguments or input files, 3 EGL, MuJoCo or ffmpeg failed.\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir, out, still;
  int w = 640, h = 480, max_frames = -1;
  double hold = 1.0;
  bool video = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "-h" || a == "--help") {
      help();
      return 0;
    } else if (a == "--out" && has) {
      out = argv[++i];
    } else if (a == "--still" && has) {
      still = argv[++i];
    } else if (a == "--no-video") {
      video = false;
    } else if (a == "--size" && has) {
      if (std::sscanf(argv[++i], "%dx%d", &w, &h) != 2 || w < 16 || h < 16 || w > 4096 ||
          h > 4096 || w % 2 || h % 2) {
        std::fprintf(stderr, "gcmsc-render: --size: even WxH in 16..4096, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (a == "--hold" && has) {
      char* end = nullptr;
      hold = std::strtod(argv[++i], &end);
      if (*end || !(hold >= 0 && hold <= 60)) {
        std::fprintf(stderr, "gcmsc-render: --hold: seconds 0..60, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (a == "--frames" && has) {
      char* end = nullptr;
      max_frames = static_cast<int>(std::strtol(argv[++i], &end, 10));
      if (*end || max_frames < 1) {
        std::fprintf(stderr, "gcmsc-render: --frames: a positive count, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (dir.empty() && a.rfind("--", 0) != 0) {
      dir = a;
    } else {
      std::fprintf(stderr, "gcmsc-render: unexpected argument '%s' (--help)\n", a.c_str());
      return 2;
    }
  }
  if (dir.empty()) {
    std::fprintf(stderr, "usage: gcmsc-render RUN_DIR [--out FILE.mp4] (--help)\n");
    return 2;
  }
  if (out.empty()) out = dir + "/video.mp4";
  std::ifstream xf(dir + "/scene.xml");
  std::stringstream xml;
  xml << xf.rdbuf();
  if (!xf || xml.str().empty()) {
    std::fprintf(stderr, "gcmsc-render: %s/scene.xml: missing or empty (gcmsc-sim --states)\n",
                 dir.c_str());
    return 2;
  }
  std::vector<gcmsc::view::SceneState> rows;
  std::string err;
  if (!gcmsc::view::readStates(dir + "/states.csv", &rows, &err)) {
    std::fprintf(stderr, "gcmsc-render: %s\n", err.c_str());
    return 2;
  }
  if (rows.empty()) {
    std::fprintf(stderr, "gcmsc-render: %s/states.csv has no rows\n", dir.c_str());
    return 2;
  }
  auto off = gcmsc::view::Offscreen::open(xml.str(), w, h, &err);
  if (!off) {
    std::fprintf(stderr, "gcmsc-render: %s\n", err.c_str());
    return 3;
  }
  if (off->nq() != static_cast<int>(rows[0].qpos.size())) {
    std::fprintf(stderr, "gcmsc-render: states.csv has %zu qpos columns, scene.xml's model %d\n",
                 rows[0].qpos.size(), off->nq());
    return 2;
  }
  const double dt = rows.size() > 1 ? rows[1].sim_t - rows[0].sim_t : 0.04;
  const int fps = static_cast<int>(std::lround(1.0 / (dt > 0 ? dt : 0.04)));
  std::FILE* pipe = nullptr;
  if (video) {
    const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                            std::to_string(off->width()) + "x" + std::to_string(off->height()) +
                            " -r " + std::to_string(fps) +
                            " -i - -c:v libx264 -preset veryfast -crf 26 -pix_fmt yuv420p "
                            "-movflags +faststart '" +
                            out + "'";
    pipe = popen(cmd.c_str(), "w");
    if (!pipe) {
      std::fprintf(stderr, "gcmsc-render: cannot start ffmpeg\n");
      return 3;
    }
  }
  const std::size_t n =
      max_frames > 0 ? std::min(rows.size(), static_cast<std::size_t>(max_frames)) : rows.size();
  const int extra = static_cast<int>(std::lround(hold * fps));
  const std::vector<unsigned char>* last = nullptr;
  bool ok = true;
  for (std::size_t i = 0; i < n && ok; ++i) {
    last = &off->render(rows[i]);
    if (pipe) ok = std::fwrite(last->data(), 1, last->size(), pipe) == last->size();
  }
  for (int i = 0; i < extra && pipe && ok; ++i)
    ok = std::fwrite(last->data(), 1, last->size(), pipe) == last->size();
  const int rc = pipe ? pclose(pipe) : 0;
  if (!ok || rc != 0) {
    std::fprintf(stderr, "gcmsc-render: ffmpeg failed writing %s (status %d)\n", out.c_str(), rc);
    return 3;
  }
  if (!still.empty() && !gcmsc::view::writePpm(still, *last, off->width(), off->height())) {
    std::fprintf(stderr, "gcmsc-render: cannot write %s\n", still.c_str());
    return 3;
  }
  std::printf("gcmsc-render: %zu frames at %d fps (%s)%s%s\n", n, fps, off->glRenderer().c_str(),
              video ? " -> " : "", video ? out.c_str() : "");
  return 0;
}
