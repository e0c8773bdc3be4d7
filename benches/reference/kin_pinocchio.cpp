// Pinocchio in C++ on modrob's exported URDF of the 6-DOF arm: time per call of
// forwardKinematics and of computeJointJacobians (FK + every joint's Jacobian in
// the WORLD frame, i.e. the spatial Jacobian of (5.26)), over 256 seeded postures
// cycled; the median over 7 rounds of the mean of CALLS calls, and the share of the
// wall time spent on a CPU (cpu_fraction; 1 on a quiet machine). Prints one JSON
// object. Built and run by kin_pinocchio.sh.
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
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

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: kin_pinocchio ARM.urdf [CALLS]\n");
    return 2;
  }
  long calls = argc > 2 ? std::atol(argv[2]) : 200000;
  pin::Model model;
  pin::urdf::buildModel(argv[1], model);
  pin::Data data(model);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < 256; ++k) {
    Eigen::VectorXd q = pin::neutral(model);
    for (pin::JointIndex j = 1; j < (pin::JointIndex)model.njoints; ++j) {
      int iq = model.idx_qs[j], nq = model.nqs[j];
      double a = u(rng);
      if (nq == 2) { q[iq] = std::cos(a); q[iq + 1] = std::sin(a); }  // continuous
      else q[iq] = a;
    }
    qs.push_back(q);
  }
  volatile double sink = 0;
  auto wall0 = std::chrono::steady_clock::now();
  std::clock_t cpu0 = std::clock();
  double fk = time_ns(calls, [&](long i) {
    pin::forwardKinematics(model, data, qs[i & 255]);
    sink = data.oMi[model.njoints - 1].translation()[0];
  });
  double fkj = time_ns(calls, [&](long i) {
    pin::computeJointJacobians(model, data, qs[i & 255]);
    sink = data.J(0, 0);
  });
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  double cpu_fraction = std::min(1.0, double(std::clock() - cpu0) / CLOCKS_PER_SEC / wall);
  std::printf("{\"cpu_fraction\": %.3f, \"nv\": %d, \"nq\": %d, \"calls\": %ld, \"fk_ns\": %.1f, \"fk_jacobians_ns\": %.1f}\n",
              cpu_fraction, (int)model.nv, (int)model.nq, calls, fk, fkj);
  (void)sink;
  return 0;
}
