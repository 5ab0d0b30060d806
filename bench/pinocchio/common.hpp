// Shared by the Pinocchio harnesses (harness.cpp, paired.cpp): the seeded random states and
// the helpers that keep timed results alive.
#pragma once

#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/multibody/model.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace bench {

using Model = pinocchio::Model;
using VectorXd = Eigen::VectorXd;

// ---------------------------------------------------------------------------------------------
// Keeping results alive: the compiler must assume the pointed-to memory is read.
template <typename T>
inline void do_not_optimize(const T& value) {
  asm volatile("" : : "r"(&value) : "memory");
}
inline volatile double g_sink = 0.0;

// ---------------------------------------------------------------------------------------------
// A small, portable RNG (splitmix64 → uniform, Box–Muller → normal) so the states are the same
// with every standard library.
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
};

struct State {
  VectorXd q, v, a, tau;
};

[[noreturn]] inline void fail(const std::string& msg, int code = 2) {
  std::cerr << "harness: " << msg << std::endl;
  std::exit(code);
}

// Loads `urdf` into `model` with mimic joints as independent joints (like dynctl); with
// `floating_base`, on a free-flyer root joint (pinocchio::JointModelFreeFlyer: q = base position,
// quaternion x y z w, joints; v = base linear and angular velocity in the base frame, joints),
// as dynctl's --floating-base. A load error fails with the file and Pinocchio's message.
inline void load_model(const std::string& urdf, bool floating_base, Model& model) {
  try {
    if (floating_base)
      pinocchio::urdf::buildModel(urdf, pinocchio::JointModelFreeFlyer(), model,
                                  /*verbose=*/false, /*mimic=*/false);
    else
      pinocchio::urdf::buildModel(urdf, model, /*verbose=*/false, /*mimic=*/false);
  } catch (const std::exception& e) {
    fail("cannot load URDF '" + urdf + "': " + e.what());
  }
}

inline std::vector<State> draw_states(const Model& model, int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<State> states(static_cast<std::size_t>(count));
  // Limits clipped to [-pi, pi] where a joint has none (continuous joints, infinite bounds).
  VectorXd lo = model.lowerPositionLimit, hi = model.upperPositionLimit;
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (!std::isfinite(lo[i]) || lo[i] < -1e10) lo[i] = -M_PI;
    if (!std::isfinite(hi[i]) || hi[i] > 1e10) hi[i] = M_PI;
    if (hi[i] < lo[i]) std::swap(lo[i], hi[i]);
  }
  const bool all_scalar = (model.nq == model.nv);
  if (!all_scalar) std::srand(static_cast<unsigned>(seed));  // randomConfiguration uses rand()
  for (State& s : states) {
    if (all_scalar) {
      s.q.resize(model.nq);
      for (int i = 0; i < model.nq; ++i) s.q[i] = lo[i] + (hi[i] - lo[i]) * rng.uniform();
    } else {
      s.q = pinocchio::randomConfiguration(model, lo, hi);
    }
    s.v.resize(model.nv);
    s.a.resize(model.nv);
    s.tau.resize(model.nv);
    for (int i = 0; i < model.nv; ++i) s.v[i] = rng.normal();
    for (int i = 0; i < model.nv; ++i) s.a[i] = rng.normal();
    for (int i = 0; i < model.nv; ++i) s.tau[i] = rng.normal();
  }
  return states;
}


}  // namespace bench
