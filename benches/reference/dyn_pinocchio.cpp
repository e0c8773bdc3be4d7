// Pinocchio in C++ on the URDFs modrob exports (the 6-DOF arm over the catalog with
// masses; the 6-DOF IMPROV assembly): time per call of rnea, computeGeneralizedGravity
// and crba over 256 seeded states cycled; the median over 7 rounds of the mean of
// CALLS calls, and the share of the wall time spent on a CPU (cpu_fraction). crba
// fills the upper triangle only (modrob's writes both). Prints one JSON object.
// Built and run by dyn_pinocchio.sh.
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

namespace pin = pinocchio;

template <class F> double time_ns(long calls, F f) {
  std::vector<double> rounds;
  for (int r = 0; r < 7; ++r) {
    auto t = std::chrono::steady_clock::now();
    for (long i = 0; i < calls; ++i) f(i);
    double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t).count();
    rounds.push_back(ns / calls);
  }
  std::sort(rounds.begin(), rounds.end());
  return rounds[3];
}

std::string robot(const char* urdf, long calls) {
  pin::Model model;
  pin::urdf::buildModel(urdf, model);
  pin::Data data(model);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI), v(-2, 2), a(-3, 3);
  std::vector<Eigen::VectorXd> qs, vs, as;
  for (int k = 0; k < 256; ++k) {
    Eigen::VectorXd q = pin::neutral(model);
    for (pin::JointIndex j = 1; j < (pin::JointIndex)model.njoints; ++j) {
      int iq = model.idx_qs[j], nq = model.nqs[j];
      double x = u(rng);
      if (nq == 2) { q[iq] = std::cos(x); q[iq + 1] = std::sin(x); }  // continuous
      else q[iq] = x;
    }
    Eigen::VectorXd qd(model.nv), qdd(model.nv);
    for (int i = 0; i < model.nv; ++i) { qd[i] = v(rng); qdd[i] = a(rng); }
    qs.push_back(q); vs.push_back(qd); as.push_back(qdd);
  }
  volatile double sink = 0;
  double tau = time_ns(calls, [&](long i) { sink = pin::rnea(model, data, qs[i & 255], vs[i & 255], as[i & 255])[0]; });
  double grav = time_ns(calls, [&](long i) { sink = pin::computeGeneralizedGravity(model, data, qs[i & 255])[0]; });
  double m = time_ns(calls, [&](long i) { sink = pin::crba(model, data, qs[i & 255])(0, 0); });
  (void)sink;
  char buf[256];
  std::snprintf(buf, sizeof buf, "{\"nv\": %d, \"rnea\": %.1f, \"gravity\": %.1f, \"crba\": %.1f}", (int)model.nv, tau, grav, m);
  return buf;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: dyn_pinocchio ARM.urdf IMPROV.urdf [CALLS]\n");
    return 2;
  }
  long calls = argc > 3 ? std::atol(argv[3]) : 200000;
  auto wall0 = std::chrono::steady_clock::now();
  std::clock_t cpu0 = std::clock();
  std::string arm = robot(argv[1], calls), improv = robot(argv[2], calls);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  double cpu_fraction = std::min(1.0, double(std::clock() - cpu0) / CLOCKS_PER_SEC / wall);
  std::printf("{\"cpu_fraction\": %.3f, \"calls\": %ld, \"arm\": %s, \"improv\": %s}\n", cpu_fraction, calls, arm.c_str(), improv.c_str());
  return 0;
}
