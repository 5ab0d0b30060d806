// Pinocchio C++ timing harness: the numbers dynctl's generated code is compared against.
//
//   harness URDF TIP [--iters N] [--batches B] [--batch-ms MS] [--states S] [--seed K]
//           [--lock J1,J2,...] [--floating-base] [--json]
//
// Loads URDF with pinocchio::urdf::buildModel (mimic joints as independent joints, like
// dynctl; with --floating-base on a JointModelFreeFlyer root, like dynctl's), optionally locks joints (buildReducedModel at the neutral configuration), draws S
// seeded random states (q uniform within the joint limits, v, a, tau standard normal) and
// times each function as a Pinocchio user calls it. Per function: B batches of N calls
// cycling over the states (N calibrated so that a batch lasts about MS milliseconds unless
// --iters is given); reports the median and the minimum over the batches of ns per call.
// Before timing, a self-check verifies the outputs against each other (aba∘rnea = id,
// M·M⁻¹ = I, C·v + g = rnea(q, v, 0), J and the FK pose against finite differences) so that a
// broken build (ABI or alignment mismatch with the wheel's libraries) fails loudly instead of
// timing garbage.
//
// Built by bench/pinocchio/build.sh; see bench/pinocchio/README.md.

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include "common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef HARNESS_VARIANT
#define HARNESS_VARIANT "unknown"
#endif
#ifndef HARNESS_CXXFLAGS
#define HARNESS_CXXFLAGS ""
#endif

namespace pin = pinocchio;
using Model = pin::Model;
using Data = pin::Data;
using VectorXd = Eigen::VectorXd;
using MatrixXd = Eigen::MatrixXd;

namespace {

using bench::do_not_optimize;
using bench::draw_states;
using bench::fail;
using bench::g_sink;
using bench::State;

// ---------------------------------------------------------------------------------------------
// Timing.
struct Options {
  std::string urdf, tip;
  long iters = 0;  // calls per batch; 0 = calibrate
  int batches = 50;
  double batch_ms = 20.0;
  int n_states = 256;
  std::uint64_t seed = 42;
  std::vector<std::string> lock;
  bool floating_base = false;
  bool json = false;
};

struct Timing {
  std::string name, call;
  double median_ns = 0, min_ns = 0;
  long calls_per_batch = 0;
};

using Clock = std::chrono::steady_clock;

// `body(i)` performs one call on state i (0 <= i < n_states).
Timing time_function(const std::string& name, const std::string& call, const Options& opt,
                     int n_states, const std::function<void(int)>& body_fn) {
  // std::function costs one indirect call (~1-2 ns) per call; the callees are far above that.
  auto run = [&](long n) {
    const auto t0 = Clock::now();
    int k = 0;
    for (long i = 0; i < n; ++i) {
      body_fn(k);
      if (++k == n_states) k = 0;
    }
    const auto t1 = Clock::now();
    return std::chrono::duration<double, std::nano>(t1 - t0).count();
  };
  long n = opt.iters;
  if (n <= 0) {
    // Calibrate: grow n until a run takes >= 2 ms, then scale to the batch target.
    n = 16;
    double t = run(n);
    while (t < 2e6 && n < (1L << 40)) {
      n *= 4;
      t = run(n);
    }
    n = std::max(1L, static_cast<long>(n * (opt.batch_ms * 1e6) / t));
  } else {
    run(std::min<long>(n, 1000));  // warm-up
  }
  std::vector<double> per_call;
  per_call.reserve(static_cast<std::size_t>(opt.batches));
  for (int b = 0; b < opt.batches; ++b) per_call.push_back(run(n) / static_cast<double>(n));
  std::sort(per_call.begin(), per_call.end());
  Timing t;
  t.name = name;
  t.call = call;
  const std::size_t m = per_call.size();
  t.median_ns = (m % 2) ? per_call[m / 2] : 0.5 * (per_call[m / 2 - 1] + per_call[m / 2]);
  t.min_ns = per_call.front();
  t.calls_per_batch = n;
  return t;
}

// ---------------------------------------------------------------------------------------------
// Self-check: the library's answers agree with each other and with finite differences.
struct Check {
  std::string name;
  double error;
};

std::vector<Check> self_check(const Model& model, const std::vector<State>& states,
                              pin::FrameIndex tip) {
  Data d(model);
  std::vector<Check> out;
  double e_aba = 0, e_minv = 0, e_cor = 0, e_grav = 0, e_jac = 0, e_fk = 0, e_dj = 0;
  const int nv = model.nv;
  for (std::size_t k = 0; k < std::min<std::size_t>(states.size(), 16); ++k) {
    const State& s = states[k];
    const VectorXd tau = pin::rnea(model, d, s.q, s.v, s.a);
    const VectorXd qdd = pin::aba(model, d, s.q, s.v, tau);
    e_aba = std::max(e_aba, (qdd - s.a).lpNorm<Eigen::Infinity>() / (1 + s.a.norm()));

    MatrixXd M = pin::crba(model, d, s.q);
    M.triangularView<Eigen::StrictlyLower>() = M.transpose().triangularView<Eigen::StrictlyLower>();
    MatrixXd Mi = pin::computeMinverse(model, d, s.q);
    Mi.triangularView<Eigen::StrictlyLower>() =
        Mi.transpose().triangularView<Eigen::StrictlyLower>();
    e_minv = std::max(e_minv, (M * Mi - MatrixXd::Identity(nv, nv)).lpNorm<Eigen::Infinity>());

    const VectorXd g = pin::computeGeneralizedGravity(model, d, s.q);
    const VectorXd zero = VectorXd::Zero(nv);
    const VectorXd nle = pin::rnea(model, d, s.q, s.v, zero);
    e_grav = std::max(e_grav, (g - pin::rnea(model, d, s.q, zero, zero)).lpNorm<Eigen::Infinity>());
    const MatrixXd C = pin::computeCoriolisMatrix(model, d, s.q, s.v);
    e_cor = std::max(e_cor, (C * s.v + g - nle).lpNorm<Eigen::Infinity>() / (1 + nle.norm()));

    // Jacobian (LOCAL_WORLD_ALIGNED: rows [v; w] of the tip origin in the base frame) against
    // central differences of the tip pose; only when q is a plain vector (nq == nv).
    pin::Data::Matrix6x J(6, nv);
    J.setZero();
    pin::computeFrameJacobian(model, d, s.q, tip, pin::LOCAL_WORLD_ALIGNED, J);
    pin::forwardKinematics(model, d, s.q);
    const pin::SE3 X0 = pin::updateFramePlacement(model, d, tip);
    if (model.nq == nv) {
      const double h = 1e-6;
      pin::Data::Matrix6x Jfd(6, nv);
      for (int i = 0; i < nv; ++i) {
        VectorXd qp = s.q, qm = s.q;
        qp[i] += h;
        qm[i] -= h;
        pin::forwardKinematics(model, d, qp);
        const pin::SE3 Xp = pin::updateFramePlacement(model, d, tip);
        pin::forwardKinematics(model, d, qm);
        const pin::SE3 Xm = pin::updateFramePlacement(model, d, tip);
        Jfd.col(i).head<3>() = (Xp.translation() - Xm.translation()) / (2 * h);
        // angular: vee(dR R^T)
        const Eigen::Matrix3d W =
            (Xp.rotation() - Xm.rotation()) / (2 * h) * X0.rotation().transpose();
        Jfd.col(i).tail<3>() << W(2, 1), W(0, 2), W(1, 0);
      }
      e_jac = std::max(e_jac, (J - Jfd).lpNorm<Eigen::Infinity>());
    }
    // FK pose from computeFrameJacobian's data == forwardKinematics + updateFramePlacement.
    pin::computeFrameJacobian(model, d, s.q, tip, pin::LOCAL_WORLD_ALIGNED, J);
    e_fk = std::max(e_fk, (d.oMf[tip].toHomogeneousMatrix() - X0.toHomogeneousMatrix())
                              .lpNorm<Eigen::Infinity>());
    // J̇q̇ (classical, LOCAL_WORLD_ALIGNED) == d/dt(J q̇) at fixed q̇, by central differences.
    pin::forwardKinematics(model, d, s.q, s.v, zero);
    const Eigen::Matrix<double, 6, 1> djqd =
        pin::getFrameClassicalAcceleration(model, d, tip, pin::LOCAL_WORLD_ALIGNED).toVector();
    if (model.nq == nv) {
      const double h = 1e-6;
      pin::Data::Matrix6x Jp(6, nv), Jm(6, nv);
      Jp.setZero();
      Jm.setZero();
      pin::computeFrameJacobian(model, d, VectorXd(s.q + h * s.v), tip, pin::LOCAL_WORLD_ALIGNED,
                                Jp);
      pin::computeFrameJacobian(model, d, VectorXd(s.q - h * s.v), tip, pin::LOCAL_WORLD_ALIGNED,
                                Jm);
      const Eigen::Matrix<double, 6, 1> fd = (Jp - Jm) * s.v / (2 * h);
      e_dj = std::max(e_dj, (fd - djqd).lpNorm<Eigen::Infinity>() / (1 + djqd.norm()));
    }
  }
  out.push_back({"aba(rnea(q,v,a)) - a", e_aba});
  out.push_back({"M*Minv - I", e_minv});
  out.push_back({"g - rnea(q,0,0)", e_grav});
  out.push_back({"C*v + g - rnea(q,v,0)", e_cor});
  out.push_back({"fk pose consistency", e_fk});
  if (model.nq == nv) {
    out.push_back({"J - finite differences", e_jac});
    out.push_back({"Jdot*v - finite differences", e_dj});
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o;
}

void usage() {
  std::cerr << "usage: harness URDF TIP [--iters N] [--batches B] [--batch-ms MS] [--states S]\n"
               "               [--seed K] [--lock JOINT1,JOINT2,...] [--floating-base] [--json]\n"
               "  URDF   robot description (loaded with pinocchio::urdf::buildModel)\n"
               "  TIP    name of the frame (link or fixed-joint frame) for J, FK and Jdot*qdot\n"
               "  --iters N      calls per batch (default: calibrated to --batch-ms)\n"
               "  --batches B    batches per function (default 50); median and min reported\n"
               "  --batch-ms MS  target batch duration when calibrating (default 20)\n"
               "  --states S     number of seeded random states cycled over (default 256)\n"
               "  --seed K       seed of the states (default 42)\n"
               "  --lock LIST    joints to lock at their neutral position (e.g. gripper fingers)\n"
               "  --floating-base  load the URDF on a free-flyer root joint (JointModelFreeFlyer)\n"
               "  --json         print one JSON object instead of a table\n";
}

Options parse_args(int argc, char** argv) {
  Options o;
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail("option " + a + " needs a value");
      return argv[++i];
    };
    auto number = [&](const std::string& v) -> double {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(x > 0)) fail("option " + a + ": bad value '" + v + "'");
      return x;
    };
    if (a == "--iters") o.iters = static_cast<long>(number(value()));
    else if (a == "--batches") o.batches = static_cast<int>(number(value()));
    else if (a == "--batch-ms") o.batch_ms = number(value());
    else if (a == "--states") o.n_states = static_cast<int>(number(value()));
    else if (a == "--seed") o.seed = static_cast<std::uint64_t>(number(value()));
    else if (a == "--json") o.json = true;
    else if (a == "--floating-base") o.floating_base = true;
    else if (a == "--lock") {
      std::stringstream ss(value());
      std::string item;
      while (std::getline(ss, item, ','))
        if (!item.empty()) o.lock.push_back(item);
    } else if (a == "-h" || a == "--help") {
      usage();
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') {
      usage();
      fail("unknown option '" + a + "'");
    } else {
      pos.push_back(a);
    }
  }
  if (pos.size() != 2) {
    usage();
    fail("expected URDF and TIP, got " + std::to_string(pos.size()) + " positional arguments");
  }
  o.urdf = pos[0];
  o.tip = pos[1];
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse_args(argc, argv);

  Model model;
  bench::load_model(opt.urdf, opt.floating_base, model);
  const std::string robot_name = model.name;
  if (!opt.lock.empty()) {
    std::vector<pin::JointIndex> ids;
    for (const std::string& j : opt.lock) {
      if (!model.existJointName(j)) fail("--lock: no joint '" + j + "' in '" + opt.urdf + "'");
      ids.push_back(model.getJointId(j));
    }
    const VectorXd q0 = pin::neutral(model);
    Model reduced;
    pin::buildReducedModel(model, ids, q0, reduced);
    reduced.name = model.name;
    model = reduced;
  }
  if (!model.existFrame(opt.tip)) {
    std::string names;
    for (const auto& f : model.frames) names += " " + f.name;
    fail("no frame '" + opt.tip + "' in '" + opt.urdf + "'; frames:" + names);
  }
  const pin::FrameIndex tip = model.getFrameId(opt.tip);
  const std::vector<State> states = draw_states(model, opt.n_states, opt.seed);
  const int ns = static_cast<int>(states.size());

  // Self-check before timing.
  const std::vector<Check> checks = self_check(model, states, tip);
  bool ok = true;
  for (const Check& c : checks)
    if (!(c.error < 1e-6)) {
      std::cerr << "harness: self-check failed: " << c.name << " = " << c.error << "\n";
      ok = false;
    }
  if (!ok) fail("self-check failed: the build does not match the Pinocchio libraries", 3);

  Data data(model);
  pin::Data::Matrix6x J(6, model.nv);
  J.setZero();
  std::vector<Timing> timings;
  auto add = [&](const char* name, const char* call, const std::function<void(int)>& f) {
    timings.push_back(time_function(name, call, opt, ns, f));
  };

  add("rnea", "rnea(model, data, q, v, a)", [&](int k) {
    const State& s = states[k];
    do_not_optimize(pin::rnea(model, data, s.q, s.v, s.a));
  });
  add("crba", "crba(model, data, q) [Convention::LOCAL default; upper triangle only]",
      [&](int k) { do_not_optimize(pin::crba(model, data, states[k].q)); });
  add("crba_world", "crba(model, data, q, Convention::WORLD) [upper triangle only]", [&](int k) {
    do_not_optimize(pin::crba(model, data, states[k].q, pin::Convention::WORLD));
  });
  add("aba", "aba(model, data, q, v, tau) [Convention::LOCAL default]", [&](int k) {
    const State& s = states[k];
    do_not_optimize(pin::aba(model, data, s.q, s.v, s.tau));
  });
  add("aba_world", "aba(model, data, q, v, tau, Convention::WORLD)", [&](int k) {
    const State& s = states[k];
    do_not_optimize(pin::aba(model, data, s.q, s.v, s.tau, pin::Convention::WORLD));
  });
  add("computeGeneralizedGravity", "computeGeneralizedGravity(model, data, q)", [&](int k) {
    do_not_optimize(pin::computeGeneralizedGravity(model, data, states[k].q));
  });
  add("nle", "nonLinearEffects(model, data, q, v) [C(q,v) v + g(q)]", [&](int k) {
    const State& s = states[k];
    do_not_optimize(pin::nonLinearEffects(model, data, s.q, s.v));
  });
  add("computeCoriolisMatrix", "computeCoriolisMatrix(model, data, q, v)", [&](int k) {
    const State& s = states[k];
    do_not_optimize(pin::computeCoriolisMatrix(model, data, s.q, s.v));
  });
  add("computeRNEADerivatives", "computeRNEADerivatives(model, data, q, v, a)", [&](int k) {
    const State& s = states[k];
    pin::computeRNEADerivatives(model, data, s.q, s.v, s.a);
    do_not_optimize(data.dtau_dq);
    do_not_optimize(data.dtau_dv);
  });
  add("computeABADerivatives", "computeABADerivatives(model, data, q, v, tau)", [&](int k) {
    const State& s = states[k];
    pin::computeABADerivatives(model, data, s.q, s.v, s.tau);
    do_not_optimize(data.ddq_dq);
    do_not_optimize(data.ddq_dv);
    do_not_optimize(data.Minv);
  });
  add("computeMinverse", "computeMinverse(model, data, q) [upper triangle only]",
      [&](int k) { do_not_optimize(pin::computeMinverse(model, data, states[k].q)); });
  add("computeFrameJacobian", "computeFrameJacobian(model, data, q, tip, LOCAL_WORLD_ALIGNED, J)",
      [&](int k) {
        pin::computeFrameJacobian(model, data, states[k].q, tip, pin::LOCAL_WORLD_ALIGNED, J);
        do_not_optimize(J);
      });
  add("jacobian_all",
      "computeJointJacobians(model, data, q) + updateFramePlacement(tip) + "
      "getFrameJacobian(tip, LOCAL_WORLD_ALIGNED, J)",
      [&](int k) {
        pin::computeJointJacobians(model, data, states[k].q);
        pin::updateFramePlacement(model, data, tip);
        pin::getFrameJacobian(model, data, tip, pin::LOCAL_WORLD_ALIGNED, J);
        do_not_optimize(J);
      });
  add("fk_tip", "forwardKinematics(model, data, q) + updateFramePlacement(model, data, tip)",
      [&](int k) {
        pin::forwardKinematics(model, data, states[k].q);
        do_not_optimize(pin::updateFramePlacement(model, data, tip));
      });
  const VectorXd a0 = VectorXd::Zero(model.nv);
  add("jdot_qdot",
      "forwardKinematics(model, data, q, v, 0) + getFrameClassicalAcceleration(tip, "
      "LOCAL_WORLD_ALIGNED)",
      [&](int k) {
        const State& s = states[k];
        pin::forwardKinematics(model, data, s.q, s.v, a0);
        const pin::Motion acc =
            pin::getFrameClassicalAcceleration(model, data, tip, pin::LOCAL_WORLD_ALIGNED);
        do_not_optimize(acc);
      });
  g_sink = data.M(0, 0) + J(0, 0);

  if (opt.json) {
    std::ostringstream o;
    o.precision(6);
    o << "{\n";
    o << "  \"robot\": \"" << json_escape(robot_name) << "\",\n";
    o << "  \"urdf\": \"" << json_escape(opt.urdf) << "\",\n";
    o << "  \"tip\": \"" << json_escape(opt.tip) << "\",\n";
    o << "  \"locked_joints\": [";
    for (std::size_t i = 0; i < opt.lock.size(); ++i)
      o << (i ? ", " : "") << "\"" << json_escape(opt.lock[i]) << "\"";
    o << "],\n";
    o << "  \"nq\": " << model.nq << ",\n  \"nv\": " << model.nv << ",\n";
    o << "  \"pinocchio_version\": \"" << PINOCCHIO_VERSION << "\",\n";
    o << "  \"eigen_version\": \"" << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
      << EIGEN_MINOR_VERSION << "\",\n";
    o << "  \"variant\": \"" << HARNESS_VARIANT << "\",\n";
    o << "  \"cxxflags\": \"" << json_escape(HARNESS_CXXFLAGS) << "\",\n";
    o << "  \"states\": " << ns << ",\n  \"seed\": " << opt.seed << ",\n";
    o << "  \"batches\": " << opt.batches << ",\n";
    o << "  \"self_check\": {";
    for (std::size_t i = 0; i < checks.size(); ++i)
      o << (i ? ", " : "") << "\"" << json_escape(checks[i].name) << "\": " << checks[i].error;
    o << "},\n";
    o << "  \"functions\": {\n";
    for (std::size_t i = 0; i < timings.size(); ++i) {
      const Timing& t = timings[i];
      o << "    \"" << t.name << "\": {\"median_ns\": " << t.median_ns
        << ", \"min_ns\": " << t.min_ns << ", \"calls_per_batch\": " << t.calls_per_batch
        << ", \"call\": \"" << json_escape(t.call) << "\"}" << (i + 1 < timings.size() ? "," : "")
        << "\n";
    }
    o << "  }\n}\n";
    std::cout << o.str();
  } else {
    std::printf("%s (nq=%d, nv=%d, tip=%s, variant=%s, Pinocchio %s)\n", robot_name.c_str(),
                model.nq, model.nv, opt.tip.c_str(), HARNESS_VARIANT, PINOCCHIO_VERSION);
    std::printf("%-14s %12s %12s %12s\n", "function", "median ns", "min ns", "calls/batch");
    for (const Timing& t : timings)
      std::printf("%-14s %12.1f %12.1f %12ld\n", t.name.c_str(), t.median_ns, t.min_ns,
                  t.calls_per_batch);
  }
  return 0;
}
