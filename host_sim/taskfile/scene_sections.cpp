// The scene description's sections of a task file: [scene] and [operator] (Scene; [task] env
// and gripper are read with the rest of [task] in taskfile.cpp).
#include "host_sim/taskfile/loader.hpp"
#include "host_sim/taskfile/units.hpp"

namespace gcmsc::taskfile {

const std::vector<std::string> kEnvironments = {"grapple_lug", "oru",  "bolt", "card",
                                                "dome",        "door", "free"};

Vec6 OperatorScript::offsetAt(double t) const {
  Vec6 off = Vec6::Zero();
  for (const auto& s : segments) {
    if (t <= s.t0) continue;
    double f = t >= s.t1 ? 1.0 : (t - s.t0) / (s.t1 - s.t0);
    off(s.joint) += f * s.delta;
  }
  return off;
}

namespace detail {

using namespace units;

void Loader::readScene(Section& s) {
  for (const std::string& k : s.keys()) {
    if (auto v = s.number(k, Need::kRequired, anyFinite("scene unit"))) {
      const std::string from = s.fileOf(k);
      const auto w = from == file ? s.where(k) : std::pair<int, int>{0, 0};
      scene.values[k] = SceneValue{*v, w.first, w.second, from == file ? "" : from};
    }
  }
  s.finish();
}

void Loader::readOperator(Section& s) {
  auto& o = scene.operator_script;
  for (auto& seg : s.tables("segments", Need::kOptional)) {
    OperatorSegment out;
    auto t0 = seg.number("t0_s", Need::kRequired, nonNegative("s"));
    auto t1 = seg.number("t1_s", Need::kRequired, nonNegative("s"));
    auto j = seg.integer("joint", Need::kRequired, 1, 6);
    auto d = seg.number("delta_deg", Need::kRequired, between(-360, 360, "deg"));
    seg.finish();
    if (!t0 || !t1 || !j || !d) continue;
    if (*t1 <= *t0) {
      seg.error("t1_s", "must be later than t0_s");
      continue;
    }
    out.t0 = secondToSecond(*t0);
    out.t1 = secondToSecond(*t1);
    out.joint = static_cast<int>(*j - 1);
    out.delta = degToRad(*d);
    o.segments.push_back(out);
  }
  if (auto v = s.number("stop_s", Need::kOptional, nonNegative("s"))) {
    o.stop_time = secondToSecond(*v);
  }
  if (auto v = s.number("end_s", Need::kOptional, nonNegative("s"))) {
    o.end_time = secondToSecond(*v);
  }
  if (auto v = s.number("abort_s", Need::kOptional, nonNegative("s"))) {
    o.abort_time = secondToSecond(*v);
  }
  s.finish();
}

}  // namespace detail

}  // namespace gcmsc::taskfile
