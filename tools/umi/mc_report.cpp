// The report of a Monte-Carlo campaign (collectCampaign, montecarlo.hpp): the success
// probability with its 95 % Wilson score interval, per-step histograms of time, env value and
// peak force, the failing samples, and Spearman rank correlations of each uncertain variable
// with success and with each step's outcomes. report.json, report.md, hist_step<N>.png and
// sensitivity.png in the campaign directory. The report holds no wall-clock figure, so the
// same samples give the same report wherever they ran.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include <toml++/toml.h>

#include "tools/umi/mc_files.hpp"
#include "tools/umi/montecarlo.hpp"

namespace gcmsc::umi {
namespace {

namespace fs = std::filesystem;

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<std::size_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && x[idx[j + 1]] == x[idx[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t m = i; m <= j; ++m) r[idx[m]] = avg;
    i = j + 1;
  }
  return r;
}

/// What the report needs per step: the samples that ran it and their outcomes.
struct StepStats {
  std::string label;
  std::vector<double> time, env, force;
  std::vector<double> wait;  ///< samples over the link: the hold before the step (one per entry)
  std::vector<int> k;        ///< sample index of each entry
  std::map<std::string, int> results;
};

std::string num(double v) {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

bool gnuplot(const std::string& script) {
  const std::string cmd = "gnuplot 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "w");
  if (!p) return false;
  std::fputs(script.c_str(), p);
  return ::pclose(p) == 0;
}

/// hist_step<N>.png: histograms of the step's time, env value and peak force.
bool plotStep(const std::string& dir, std::size_t i, const StepStats& s,
              const std::string& env_unit) {
  const std::string dat = dir + "/hist_step" + std::to_string(i + 1) + ".dat";
  std::ofstream f(dat);
  for (std::size_t j = 0; j < s.time.size(); ++j)
    f << s.time[j] << " " << s.env[j] << " " << s.force[j] << "\n";
  f.close();
  std::string sc =
      "set terminal pngcairo noenhanced size 1200,400 font 'DejaVu Sans,10'\n"
      "set output '" +
      dir + "/hist_step" + std::to_string(i + 1) +
      ".png'\n"
      "set style fill solid 0.6 border -1\nset grid\nset ylabel 'samples'\n"
      "set multiplot layout 1,3 title 'step " +
      std::to_string(i + 1) + " " + s.label + ": " + std::to_string(s.time.size()) + " samples'\n";
  const char* what[3] = {"duration (s)", "env at the end", "peak |contact force| (N)"};
  for (int c = 0; c < 3; ++c) {
    const std::vector<double>& v = c == 0 ? s.time : c == 1 ? s.env : s.force;
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    const double w = std::max((*mx - *mn) / 20.0, 1e-6);
    char b[400];
    std::snprintf(b, sizeof b,
                  "set xlabel '%s%s'\nbw=%.9g\nset boxwidth bw\n"
                  "plot '%s' using (bw*floor($%d/bw)+bw/2):(1) "
                  "smooth frequency with boxes notitle\n",
                  what[c], c == 1 ? env_unit.c_str() : "", w, dat.c_str(), c + 1);
    sc += b;
  }
  sc += "unset multiplot\n";
  return gnuplot(sc);
}

/// sensitivity.png: Spearman's rho of each variable with success.
bool plotSensitivity(const std::string& dir, const std::vector<std::string>& names,
                     const std::vector<double>& rho) {
  const std::string dat = dir + "/sensitivity.dat";
  std::ofstream f(dat);
  for (std::size_t i = 0; i < names.size(); ++i)
    f << i << " " << (std::isfinite(rho[i]) ? rho[i] : 0.0) << " \"" << names[i] << "\"\n";
  f.close();
  const std::string sc =
      "set terminal pngcairo noenhanced size 900," + std::to_string(200 + 30 * names.size()) +
      " font 'DejaVu Sans,10'\nset output '" + dir +
      "/sensitivity.png'\n"
      "set title 'Spearman rank correlation with success (all steps accepted); n/a (no failure "
      "or no spread) drawn as 0'\n"
      "set xrange [-1:1]\nset grid x\nset style fill solid 0.6 border -1\nset yrange [-0.7:" +
      std::to_string(names.size()) +
      "-0.3]\nset ytics nomirror\nset xlabel 'rho'\n"
      "plot '" +
      dat + "' using (($2)/2):1:(abs($2)/2):(0.35):ytic(3) with boxxyerror notitle\n";
  return gnuplot(sc);
}

}  // namespace

void wilson95(int k, int n, double* lo, double* hi) {
  if (n <= 0) {
    *lo = 0.0;
    *hi = 1.0;
    return;
  }
  const double z = 1.959963984540054, nn = n, p = k / nn;
  const double c = (p + z * z / (2 * nn)) / (1 + z * z / nn);
  const double h = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / (1 + z * z / nn);
  *lo = std::max(0.0, c - h);
  *hi = std::min(1.0, c + h);
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 3) return std::nan("");
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double n = static_cast<double>(x.size()), m = (n + 1) / 2;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - m) * (ry[i] - m);
    sxx += (rx[i] - m) * (rx[i] - m);
    syy += (ry[i] - m) * (ry[i] - m);
  }
  if (sxx <= 0 || syy <= 0) return std::nan("");
  return sxy / std::sqrt(sxx * syy);
}

int collectCampaign(const std::string& dir, bool plot, CampaignReport* out) {
  CampaignSpec spec;
  std::string err;
  if (!readCampaignSpec(dir, spec, err)) {
    std::fprintf(stderr, "gcmsc-umi: %s\n", err.c_str());
    return 2;
  }
  Campaign c;
  if (const int rc = loadCampaign(spec, dir, c)) return rc;
  if (c.spec.fingerprint != spec.fingerprint)
    std::fprintf(stderr,
                 "gcmsc-umi: warning: the campaign's files changed since it ran (fingerprint %s, "
                 "now %s); the report is of the samples as they ran\n",
                 spec.fingerprint.c_str(), c.spec.fingerprint.c_str());
  const std::vector<std::string> names = c.unc.variables();
  std::vector<SampleRecord> rs;
  for (int k = 0; k < spec.samples; ++k) {
    const std::string p = samplePath(dir, k, ".toml");
    if (!fs::exists(p)) continue;
    SampleRecord r;
    if (!readSample(p, r, err) || r.values.size() != names.size()) {
      std::fprintf(stderr, "gcmsc-umi: %s (left out)\n", err.c_str());
      continue;
    }
    rs.push_back(r);
  }
  CampaignReport rep;
  rep.planned = spec.samples;
  rep.done = static_cast<int>(rs.size());
  for (const auto& r : rs) rep.successes += r.success ? 1 : 0;
  rep.p = rep.done ? double(rep.successes) / rep.done : 0.0;
  wilson95(rep.successes, rep.done, &rep.lo, &rep.hi);
  if (out) *out = rep;

  const std::size_t nsteps = c.seq.steps.size();
  std::vector<StepStats> st(nsteps);
  for (std::size_t i = 0; i < nsteps; ++i) st[i].label = c.seq.steps[i].label;
  for (const auto& r : rs)
    for (std::size_t i = 0; i < std::min(nsteps, r.steps.size()); ++i) {
      const StepOutcome& o = r.steps[i];
      st[i].results[o.ran ? o.result : "not reached"]++;
      if (!o.ran) continue;
      st[i].time.push_back(o.time_s);
      st[i].env.push_back(o.env);
      st[i].force.push_back(o.peak_force_n);
      st[i].k.push_back(r.k);
      if (o.wait_s) st[i].wait.push_back(*o.wait_s);
    }
  // Samples over the link (link.* draws) have each step's hold before it started.
  const bool waits = c.unc.hasLink();
  // Sensitivity: rho of each variable with success, and with each step's outcomes.
  std::vector<double> succ;
  for (const auto& r : rs) succ.push_back(r.success ? 1.0 : 0.0);
  std::vector<double> rho_success(names.size());
  toml::array sens;
  for (std::size_t v = 0; v < names.size(); ++v) {
    std::vector<double> x;
    for (const auto& r : rs) x.push_back(r.values[v]);
    rho_success[v] = spearman(x, succ);
    toml::table e{{"variable", names[v]}};
    e.insert("rho_success", std::isfinite(rho_success[v]) ? rho_success[v] : 0.0);
    e.insert("rho_success_defined", std::isfinite(rho_success[v]));
    toml::array per;
    for (std::size_t i = 0; i < nsteps; ++i) {
      std::vector<double> xv;
      for (int k : st[i].k)
        for (const auto& r : rs)
          if (r.k == k) xv.push_back(r.values[v]);
      toml::table ps{{"step", static_cast<int64_t>(i + 1)}};
      const double a = spearman(xv, st[i].time), b = spearman(xv, st[i].env),
                   f = spearman(xv, st[i].force);
      ps.insert("rho_time", std::isfinite(a) ? a : 0.0);
      ps.insert("rho_env", std::isfinite(b) ? b : 0.0);
      ps.insert("rho_peak_force", std::isfinite(f) ? f : 0.0);
      if (waits) {
        const double w = spearman(xv, st[i].wait);
        ps.insert("rho_wait", std::isfinite(w) ? w : 0.0);
      }
      per.push_back(ps);
    }
    e.insert("steps", per);
    sens.push_back(e);
  }

  // report.json
  toml::array fails, steps;
  for (const auto& r : rs) {
    if (r.success) continue;
    char b[20];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(r.seed));
    fails.push_back(toml::table{{"sample", r.k}, {"seed", b}, {"cause", r.cause}});
  }
  for (std::size_t i = 0; i < nsteps; ++i) {
    toml::table res;
    for (const auto& kv : st[i].results) res.insert(kv.first, kv.second);
    auto stats = [&](const std::vector<double>& v) {
      if (v.empty()) return toml::table{{"n", 0}};
      std::vector<double> s = v;
      std::sort(s.begin(), s.end());
      const double mean = std::accumulate(s.begin(), s.end(), 0.0) / double(s.size());
      return toml::table{{"n", static_cast<int64_t>(s.size())},
                         {"min", s.front()},
                         {"median", s[s.size() / 2]},
                         {"max", s.back()},
                         {"mean", mean}};
    };
    toml::table step{{"step", static_cast<int64_t>(i + 1)},
                     {"label", st[i].label},
                     {"results", res},
                     {"time_s", stats(st[i].time)},
                     {"env", stats(st[i].env)},
                     {"peak_force_n", stats(st[i].force)}};
    if (waits) step.insert("wait_s", stats(st[i].wait));
    steps.push_back(step);
  }
  toml::array vars;
  for (const auto& n : names) vars.push_back(n);
  toml::table j{{"sequence", spec.sequence},
                {"uncertainty", spec.uncertainty},
                {"seed", std::to_string(spec.seed)},
                {"path", spec.direct ? "direct" : "can"},
                {"planned", rep.planned},
                {"done", rep.done},
                {"partial", rep.partial()},
                {"successes", rep.successes},
                {"p_success", rep.p},
                {"interval", "Wilson score, 95 %"},
                {"p_lower", rep.lo},
                {"p_upper", rep.hi},
                {"variables", vars},
                {"steps", steps},
                {"failures", fails},
                {"sensitivity", sens}};
  {
    std::ofstream f(dir + "/report.json");
    f << toml::json_formatter{j} << "\n";
  }
  // report.md
  std::ostringstream md;
  md << "# Monte-Carlo prediction: " << c.seq.name << "\n\n"
     << "Sequence `" << spec.sequence << "`, uncertainty `" << spec.uncertainty << "` ("
     << c.unc.name << "), campaign seed " << spec.seed << ", " << (spec.direct ? "direct" : "CAN")
     << " path.\n\n"
     << "**P(every step accepted) = " << num(rep.p) << "**, 95 % Wilson score interval ["
     << num(rep.lo) << ", " << num(rep.hi) << "], " << rep.successes << " of " << rep.done
     << " samples"
     << (rep.partial() ? " (PARTIAL: " + std::to_string(rep.done) + " of " +
                             std::to_string(rep.planned) + " planned samples)"
                       : "")
     << ".\n\nUncertainty:\n\n```\n"
     << c.unc.describe() << "```\n\n## Steps\n\n"
     << "| step | results | time s (min / median / max) | env | peak force N |"
     << (waits ? " held still before it s |\n|---|---|---|---|---|---|\n"
               : "\n|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < nsteps; ++i) {
    std::string res;
    for (const auto& kv : st[i].results) res += kv.first + " " + std::to_string(kv.second) + "; ";
    auto mmm = [](std::vector<double> v) {
      if (v.empty()) return std::string("-");
      std::sort(v.begin(), v.end());
      return num(v.front()) + " / " + num(v[v.size() / 2]) + " / " + num(v.back());
    };
    md << "| " << i + 1 << " " << st[i].label << " | " << res << " | " << mmm(st[i].time) << " | "
       << mmm(st[i].env) << " | " << mmm(st[i].force) << " |"
       << (waits ? " " + mmm(st[i].wait) + " |\n" : "\n");
  }
  md << "\nHistograms: `hist_step<N>.png`.\n\n## Failing samples (" << fails.size() << ")\n\n";
  int shown = 0;
  for (const auto& r : rs) {
    if (r.success || ++shown > 50) continue;
    char b[24];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(r.seed));
    md << "- sample " << r.k << " (seed " << b << "): " << r.cause
       << " — rerun: `gcmsc-umi simulate ... --sample " << r.k << "`\n";
  }
  if (shown > 50) md << "- ... " << shown - 50 << " more in report.json\n";
  md << "\n## Sensitivity (Spearman rank correlation with success; `sensitivity.png`)\n\n"
     << "| variable | rho(success) |\n|---|---|\n";
  for (std::size_t v = 0; v < names.size(); ++v)
    md << "| " << names[v] << " | " << num(rho_success[v]) << " |\n";
  std::ofstream(dir + "/report.md") << md.str();

  if (plot) {
    for (std::size_t i = 0; i < nsteps; ++i)
      if (!st[i].time.empty())
        plotStep(dir, i, st[i], " (the scene env unit, host_sim/envs/README.md)");
    if (!names.empty()) plotSensitivity(dir, names, rho_success);
  }
  // Terminal summary.
  std::printf(
      "campaign %s: %d of %d samples%s; P(every step accepted) = %.3f, 95 %% Wilson "
      "interval [%.3f, %.3f]; %zu failing\n",
      dir.c_str(), rep.done, rep.planned, rep.partial() ? " (PARTIAL)" : "", rep.p, rep.lo, rep.hi,
      fails.size());
  shown = 0;
  for (const auto& r : rs)
    if (!r.success && ++shown <= 5) std::printf("  failing: sample %d: %s\n", r.k, r.cause.c_str());
  std::vector<std::size_t> order(names.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double x = std::isfinite(rho_success[a]) ? std::abs(rho_success[a]) : -1;
    const double y = std::isfinite(rho_success[b]) ? std::abs(rho_success[b]) : -1;
    return x > y;
  });
  for (std::size_t i = 0; i < std::min<std::size_t>(3, order.size()); ++i)
    std::printf("  sensitivity: %s rho(success) = %s\n", names[order[i]].c_str(),
                num(rho_success[order[i]]).c_str());
  std::printf("report: %s/report.md, %s/report.json\n", dir.c_str(), dir.c_str());
  return 0;
}

}  // namespace gcmsc::umi
