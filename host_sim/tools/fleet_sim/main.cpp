// fleet_sim: the slides' unicycle fleet under HQP-MPC (core/mpc UnicycleFleet): N nonlinear
// unicycles integrated by RK4 (10 substeps per control period), the MPC every period, driven
// into a circle of radius r around a centroid that follows a reference path. Writes
//   OUT/fleet.csv         time, centroid (reference and actual), errors, solve time, states, inputs
//   OUT/fleet.png         trajectories and formation errors (gnuplot)
//   OUT/fleet.gif         animation (gnuplot gif animate)    OUT/fleet_frames.png  frame strip
// Exit code: 0 when the formation is reached (radius and centroid errors within --tolerance)
// by --deadline seconds and kept to the end; 1 when not; 2 on bad arguments.
//
//   fleet_sim [--n N] [--horizon P] [--radius R] [--path static|line|circle] [--speed V]
//             [--v-max V] [--omega-max W] [--min-distance D] [--seed S] [--duration T]
//             [--deadline T] [--tolerance E] [--out DIR] [--no-plots]
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/mpc/unicycle_fleet.h"

namespace {

using hqpctl::mpc::FleetSettings;
using hqpctl::mpc::UnicycleFleet;

struct Args {
  int n = 5;
  int horizon = 10;
  double radius = 1.0;
  std::string path = "line";
  double speed = 0.2;
  double v_max = 1.0;
  double omega_max = 2.0;
  double min_distance = 0.3;
  unsigned seed = 1;
  double duration = 30.0;
  double deadline = 15.0;
  double tolerance = 0.05;
  double dt = 0.1;
  std::string out = "build/host/out/fleet";
  bool plots = true;
};

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Centroid reference at time t.
void centroid_path(const Args& a, double t, double* p) {
  if (a.path == "static") {
    p[0] = 0.0;
    p[1] = 0.0;
  } else if (a.path == "line") {
    p[0] = a.speed * t;
    p[1] = 0.0;
  } else {  // circle of radius 2 around (0, 2) from the origin
    const double w = a.speed / 2.0;
    p[0] = 2.0 * std::sin(w * t);
    p[1] = 2.0 - 2.0 * std::cos(w * t);
  }
}

// One RK4 step of a unicycle over h.
void rk4(double* x, double v, double w, double h) {
  auto f = [&](const double* s, double* d) {
    d[0] = v * std::cos(s[2]);
    d[1] = v * std::sin(s[2]);
    d[2] = w;
  };
  double k1[3], k2[3], k3[3], k4[3], s[3];
  f(x, k1);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + 0.5 * h * k1[i];
  f(s, k2);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + 0.5 * h * k2[i];
  f(s, k3);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + h * k3[i];
  f(s, k4);
  for (int i = 0; i < 3; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

struct Sample {
  double t, cref[2], c[2], centroid_err, radius_err, min_dist, ms;
  int iterations;
  std::vector<double> q, u;
};

void write_gif_script(const Args& a, const std::vector<Sample>& log, const std::string& csv, const std::string& gif,
                      const std::string& strip, const std::string& file) {
  FILE* f = std::fopen(file.c_str(), "w");
  if (!f) return;
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  for (const Sample& s : log)
    for (int i = 0; i < a.n; ++i)
      for (int c = 0; c < 2; ++c) {
        lo[c] = std::min(lo[c], s.q[static_cast<size_t>(3 * i + c)]);
        hi[c] = std::max(hi[c], s.q[static_cast<size_t>(3 * i + c)]);
      }
  const double m = a.radius * 0.5;
  std::fprintf(f, "set datafile separator ','\nset size ratio -1\nset grid\nunset key\n");
  std::fprintf(f, "xc(i) = 11 + 5 * (i - 1)\nyc(i) = 12 + 5 * (i - 1)\nhc(i) = 13 + 5 * (i - 1)\n");
  std::fprintf(f, "set xrange [%g:%g]\nset yrange [%g:%g]\n", lo[0] - m, hi[0] + m, lo[1] - m, hi[1] + m);
  // 'every' counts the CSV's header as line 0: data row r is line r + 1.
  auto frame = [&](size_t r) {
    const Sample& s = log[r];
    const size_t row = r + 1;
    std::fprintf(f, "set title 't = %.1f s'\n", s.t);
    std::fprintf(f, "set object 1 circle at %g,%g size %g fc rgb 'gray' dt 2\n", s.c[0], s.c[1], a.radius);
    std::fprintf(
        f, "plot for [i=1:%d] '%s' every ::1::%zu using (column(xc(i))):(column(yc(i))) with lines lw 1 lc i, \\\n",
        a.n, csv.c_str(), row);
    std::fprintf(f,
                 "     for [i=1:%d] '%s' every ::%zu::%zu using (column(xc(i))):(column(yc(i))):"
                 "(0.15*cos(column(hc(i)))):(0.15*sin(column(hc(i)))) with vectors lw 2 lc i, \\\n",
                 a.n, csv.c_str(), row, row);
    std::fprintf(f, "     '%s' every ::%zu::%zu using 4:5 with points pt 7 lc rgb 'black', \\\n", csv.c_str(), row,
                 row);
    std::fprintf(f, "     '%s' every ::%zu::%zu using 2:3 with points pt 3 lc rgb 'red'\n", csv.c_str(), row, row);
  };
  std::fprintf(f, "set terminal gif animate delay 8 size 600,600\nset output '%s'\n", gif.c_str());
  const size_t stride = std::max<size_t>(1, log.size() / 75);
  for (size_t row = 0; row < log.size(); row += stride) frame(row);
  std::fprintf(f, "set output\n");
  std::fprintf(f, "set terminal pngcairo size 1500,1000 font ',10' noenhanced\nset output '%s'\n", strip.c_str());
  std::fprintf(f, "set multiplot layout 2,3\n");
  for (int k = 0; k < 6; ++k) frame(std::min(log.size() - 1, static_cast<size_t>(k) * (log.size() - 1) / 5));
  std::fprintf(f, "unset multiplot\nset output\n");
  std::fclose(f);
}

bool write_csv(const Args& a, const std::vector<Sample>& log, const std::string& csv) {
  FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "t,cx_ref,cy_ref,cx,cy,centroid_err,radius_err,min_dist,solve_ms,qp_iterations");
  for (int i = 1; i <= a.n; ++i) std::fprintf(f, ",x%d,y%d,th%d,v%d,w%d", i, i, i, i, i);
  std::fprintf(f, "\n");
  for (const Sample& s2 : log) {
    std::fprintf(f, "%.3f,%.9g,%.9g,%.9g,%.9g,%.6e,%.6e,%.6e,%.4f,%d", s2.t, s2.cref[0], s2.cref[1], s2.c[0], s2.c[1],
                 s2.centroid_err, s2.radius_err, s2.min_dist, s2.ms, s2.iterations);
    for (int i = 0; i < a.n; ++i)
      std::fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g", s2.q[static_cast<size_t>(3 * i)],
                   s2.q[static_cast<size_t>(3 * i + 1)], s2.q[static_cast<size_t>(3 * i + 2)],
                   s2.u[static_cast<size_t>(2 * i)], s2.u[static_cast<size_t>(2 * i + 1)]);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
  return true;
}

// PNG (host_sim/scripts/plot_fleet.gp), GIF and frame strip (a generated gnuplot script).
void make_plots(const Args& a, const std::vector<Sample>& log, const std::string& csv, std::string* png,
                std::string* gif, std::string* strip) {
  *png = a.out + "/fleet.png";
  *gif = a.out + "/fleet.gif";
  *strip = a.out + "/fleet_frames.png";
  char cmd[2048];
  std::snprintf(cmd, sizeof cmd,
                "gnuplot -e \"csv='%s'; png='%s'; n=%d; r=%g; dmin=%g; title='fleet_sim N=%d P=%d path=%s'\" %s "
                "2> %s/gnuplot.log",
                csv.c_str(), png->c_str(), a.n, a.radius, a.min_distance, a.n, a.horizon, a.path.c_str(),
                HQPCTL_FLEET_PLOT_SCRIPT, a.out.c_str());
  if (std::system(cmd) != 0) *png = "(gnuplot failed: see " + a.out + "/gnuplot.log)";
  const std::string script = a.out + "/fleet_anim.gp";
  write_gif_script(a, log, csv, *gif, *strip, script);
  std::snprintf(cmd, sizeof cmd, "gnuplot %s 2>> %s/gnuplot.log", script.c_str(), a.out.c_str());
  if (std::system(cmd) != 0) *gif = *strip = "(gnuplot failed: see " + a.out + "/gnuplot.log)";
}

template <int N, int P>
int run(const Args& a) {
  auto fleet = std::make_unique<UnicycleFleet<double, N, P>>();  // large: heap in this host tool
  if (!fleet->resize(a.n, a.horizon)) return 2;
  FleetSettings& s = fleet->settings();
  s.dt = a.dt;
  s.radius = a.radius;
  s.v_max = a.v_max;
  s.omega_max = a.omega_max;
  s.min_distance = a.min_distance;
  fleet->mpc().solver().options().max_qp_iterations = 5000;
  std::mt19937 g(a.seed);
  std::uniform_real_distribution<double> U(-2.0, 2.0), H(-M_PI, M_PI);
  std::vector<double> q(static_cast<size_t>(3 * a.n));
  for (int i = 0; i < a.n; ++i) {  // random start, at least 2 d_min apart
    for (int tries = 0; tries < 1000; ++tries) {
      q[static_cast<size_t>(3 * i)] = U(g);
      q[static_cast<size_t>(3 * i + 1)] = U(g);
      bool ok = true;
      for (int j = 0; j < i; ++j)
        ok = ok &&
             std::hypot(q[static_cast<size_t>(3 * i)] - q[static_cast<size_t>(3 * j)],
                        q[static_cast<size_t>(3 * i + 1)] - q[static_cast<size_t>(3 * j + 1)]) > 2 * a.min_distance;
      if (ok) break;
    }
    q[static_cast<size_t>(3 * i + 2)] = H(g);
  }
  const int steps = static_cast<int>(std::lround(a.duration / a.dt));
  std::vector<Sample> log;
  log.reserve(static_cast<size_t>(steps));
  int failures = 0;
  double min_dist_run = 1e9;
  for (int step = 0; step < steps; ++step) {
    const double t = step * a.dt;
    for (int k = 0; k <= a.horizon; ++k) {
      double p[2];
      centroid_path(a, t + k * a.dt, p);
      fleet->centroid_ref(k, 0) = p[0];
      fleet->centroid_ref(k, 1) = p[1];
    }
    const double t0 = cpu_ms();
    const hqpctl::hqp::Status st = fleet->step(q.data());
    const double ms = cpu_ms() - t0;
    if (st != hqpctl::hqp::Status::kOptimal) {
      ++failures;
      int lvl = -1;
      for (int p = 0; p < fleet->mpc().solver().num_levels(); ++p)
        if (fleet->mpc().solver().level(p).status != hqpctl::hqp::Status::kOptimal && lvl < 0) lvl = p;
      std::fprintf(stderr, "fleet_sim: t = %.1f s: %s (level %d: %s, QP %s)\n", t, hqpctl::hqp::to_string(st), lvl,
                   lvl >= 0 ? hqpctl::hqp::to_string(fleet->mpc().solver().level(lvl).status) : "-",
                   lvl >= 0 ? hqpctl::qp::to_string(fleet->mpc().solver().level(lvl).qp_status) : "-");
    }
    const auto e = fleet->errors(q.data());
    Sample smp;
    smp.t = t;
    centroid_path(a, t, smp.cref);
    smp.c[0] = smp.c[1] = 0;
    for (int i = 0; i < a.n; ++i)
      for (int c = 0; c < 2; ++c) smp.c[c] += q[static_cast<size_t>(3 * i + c)] / a.n;
    smp.centroid_err = e.centroid;
    smp.radius_err = e.radius;
    smp.min_dist = a.n > 1 ? e.min_distance : 0.0;
    min_dist_run = std::min(min_dist_run, smp.min_dist);
    smp.ms = ms;
    smp.iterations = fleet->mpc().solver().total_iterations();
    smp.q = q;
    smp.u.assign(fleet->u0(), fleet->u0() + 2 * a.n);
    log.push_back(smp);
    for (int i = 0; i < a.n; ++i)
      for (int sub = 0; sub < 10; ++sub)
        rk4(&q[static_cast<size_t>(3 * i)], smp.u[static_cast<size_t>(2 * i)], smp.u[static_cast<size_t>(2 * i + 1)],
            a.dt / 10);
  }
  // formation reached: first time from which every later sample is within the tolerance
  double reached = -1;
  for (size_t k = log.size(); k-- > 0;) {
    if (log[k].radius_err > a.tolerance || log[k].centroid_err > a.tolerance) break;
    reached = log[k].t;
  }
  const std::string csv = a.out + "/fleet.csv";
  if (!write_csv(a, log, csv)) {
    std::fprintf(stderr, "fleet_sim: cannot write %s (does %s exist?)\n", csv.c_str(), a.out.c_str());
    return 2;
  }
  std::vector<double> ms;
  for (const Sample& s2 : log) ms.push_back(s2.ms);
  std::sort(ms.begin(), ms.end());
  std::string png = "(no plots)", gif = "(no plots)", strip = "(no plots)";
  if (a.plots) make_plots(a, log, csv, &png, &gif, &strip);
  const Sample& last = log.back();
  std::printf("fleet_sim: N=%d horizon=%d radius=%g path=%s seed=%u: %d steps, %d not optimal\n", a.n, a.horizon,
              a.radius, a.path.c_str(), a.seed, steps, failures);
  std::printf("  formation %s (tolerance %g m, deadline %g s)\n",
              reached >= 0 && reached <= a.deadline ? "reached" : "NOT reached", a.tolerance, a.deadline);
  if (reached >= 0) std::printf("  reached at t = %.1f s and kept to the end\n", reached);
  std::printf("  final: radius error %.2e m, centroid error %.2e m; min distance over the run %.3f m (d_min %g)\n",
              last.radius_err, last.centroid_err, min_dist_run, a.min_distance);
  std::printf("  MPC step (thread CPU): median %.2f ms, max %.2f ms\n", ms[ms.size() / 2], ms.back());
  std::printf("  csv %s\n  png %s\n  gif %s\n  frames %s\n", csv.c_str(), png.c_str(), gif.c_str(), strip.c_str());
  return reached >= 0 && reached <= a.deadline && failures == 0 ? 0 : 1;
}

bool parse(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--no-plots") {
      a->plots = false;
      continue;
    }
    if (i + 1 >= argc) return false;
    const char* v = argv[++i];
    char* end = nullptr;
    const double d = std::strtod(v, &end);
    const bool num = end && *end == '\0';
    if (k == "--n" && num)
      a->n = static_cast<int>(d);
    else if (k == "--horizon" && num)
      a->horizon = static_cast<int>(d);
    else if (k == "--radius" && num && d > 0)
      a->radius = d;
    else if (k == "--path")
      a->path = v;
    else if (k == "--speed" && num)
      a->speed = d;
    else if (k == "--v-max" && num && d > 0)
      a->v_max = d;
    else if (k == "--omega-max" && num && d > 0)
      a->omega_max = d;
    else if (k == "--min-distance" && num && d >= 0)
      a->min_distance = d;
    else if (k == "--seed" && num)
      a->seed = static_cast<unsigned>(d);
    else if (k == "--duration" && num && d > 0)
      a->duration = d;
    else if (k == "--deadline" && num && d > 0)
      a->deadline = d;
    else if (k == "--tolerance" && num && d > 0)
      a->tolerance = d;
    else if (k == "--dt" && num && d > 0)
      a->dt = d;
    else if (k == "--out")
      a->out = v;
    else
      return false;
  }
  return a->path == "static" || a->path == "line" || a->path == "circle";
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse(argc, argv, &a)) {
    std::fprintf(stderr,
                 "usage: fleet_sim [--n N] [--horizon P] [--radius R] [--path static|line|circle] [--speed V]\n"
                 "                 [--v-max V] [--omega-max W] [--min-distance D] [--seed S] [--duration T]\n"
                 "                 [--deadline T] [--tolerance E] [--dt S] [--out DIR] [--no-plots]\n"
                 "  capacities: N <= 2 with horizon <= 40, N <= 5 with horizon <= 20, N <= 10 with horizon <= 10\n");
    return 2;
  }
  std::system(("mkdir -p '" + a.out + "'").c_str());
  if (a.n >= 1 && a.n <= 2 && a.horizon >= 1 && a.horizon <= 40) return run<2, 40>(a);
  if (a.n >= 1 && a.n <= 5 && a.horizon >= 1 && a.horizon <= 20) return run<5, 20>(a);
  if (a.n >= 1 && a.n <= 10 && a.horizon >= 1 && a.horizon <= 10) return run<10, 10>(a);
  std::fprintf(stderr, "fleet_sim: N = %d with horizon %d is beyond the compiled capacities\n", a.n, a.horizon);
  return 2;
}
