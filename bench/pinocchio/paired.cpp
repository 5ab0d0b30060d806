// Pinocchio's side of the paired, interleaved benchmark: plain Pinocchio and Pinocchio +
// CppADCodeGen, one timing window per request, driven over stdin by benches/benches/paired.rs
// (which times the generated and generic Rust columns in the windows between).
//
//   harness-paired URDF TIP --cache DIR [--cg-flags "FLAG ..."] [--states S] [--seed K]
//                  [--threads T] [--generate-only] [--floating-base] [--no-cg]
//                  [--contacts KIND:REFERENCE:FRAME,FRAME,...]
//
// Start-up (never timed): loads URDF (mimic joints as independent joints, like dynctl; with
// --floating-base on a JointModelFreeFlyer root joint, like dynctl's --floating-base), draws S
// seeded random states, generates the CppADCodeGen libraries into DIR unless DIR already holds
// them for the same flags (cg_generate.cpp), loads them, and checks every CG output against
// plain Pinocchio on 16 states (max |CG - plain| / max(1, max |plain|) <= 1e-12; exit 3
// otherwise); with --no-cg there are no CG libraries and only the `pinocchio` column (for large
// floating-base robots, whose CG libraries take long to build). Then prints one line `ready {JSON}` (robot, dimensions, per-library taping and
// gcc times, check errors) and serves requests, one per stdin line:
//
//   window COLUMN FUNCTION MS SUB   SUB sub-batches of n calls each, cycling over the states
//                                   (n calibrated at the first request so that a sub-batch
//                                   takes MS/SUB ms); answers the median ns per call of the
//                                   sub-batches, in this thread's CPU time
//   check FUNCTION X...             one untimed call at the state X (q, v, tau: nq + 2 nv
//                                   numbers, Pinocchio's joint order) of constraint_dynamics
//                                   (answers q̈ then λ, data.lambda_c) or
//                                   constraint_dynamics_derivatives (answers ∂q̈/∂q, ∂q̈/∂v,
//                                   ∂q̈/∂τ, ∂λ/∂q, ∂λ/∂v, ∂λ/∂τ, each row-major), for the
//                                   driver's check against dynctl before the rounds
//   quit
//
// --contacts: the constraint set of the constrained-dynamics rows, one RigidConstraintModel of
// KIND (3D = CONTACT_3D, 6D = CONTACT_6D) per FRAME with the world (joint1 = the frame's parent
// joint, joint1_placement = the frame's placement, joint2 = 0 at the identity), in REFERENCE
// (LOCAL or LOCAL_WORLD_ALIGNED), no Baumgarte gains (Kp = Kd = 0), and the default
// ProximalSettings (mu = 0, one iteration: the exact solve); initConstraintDynamics once at
// start-up (its allocation, as Data's), then `constraint_dynamics` times
// constraintDynamics(model, data, q, v, tau, models, datas, settings) and
// `constraint_dynamics_derivatives` times it followed by computeConstraintDynamicsDerivatives
// (which needs it at the same state), as dynctl's constraint_dynamics_derivatives does both.
//
// COLUMN is `pinocchio` (the `pin` wheel's compiled library, as a user links it),
// `pinocchio_cg`, or `pinocchio_par`: Pinocchio's own batching, `rneaInParallel` /
// `abaInParallel` over a `ModelPool` on T OpenMP threads (default 2), one call = all S states
// (the columns of nq × S and nv × S matrices), timed in wall-clock time (the thread's CPU clock
// would count one thread of T) and answered per state; `-` for the functions it lacks (it has
// τ and q̈ only); FUNCTION is dynctl's name (inverse_dynamics, mass_matrix, forward_dynamics,
// mass_matrix_inverse, jacobian, constraint_dynamics, constraint_dynamics_derivatives) or
// rnea_derivatives / aba_derivatives. A CG call is what
// Pinocchio's CodeGen*::evalFunction does: pack the inputs, the library's forward-zero function,
// unpack the outputs (upper triangles for M and M⁻¹, row-major blocks for the derivatives).
//
// Built by bench/pinocchio/build.sh --paired; see bench/pinocchio/README.md.

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/constrained-dynamics-derivatives.hpp>
#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/parallel/aba.hpp>
#include <pinocchio/algorithm/parallel/rnea.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/pool.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <cppad/cg.hpp>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <sys/stat.h>

#include "cg_generate.hpp"
#include "common.hpp"

#ifndef HARNESS_CXXFLAGS
#define HARNESS_CXXFLAGS ""
#endif

namespace pin = pinocchio;
using Model = pin::Model;
using Data = pin::Data;
using VectorXd = Eigen::VectorXd;
using MatrixXd = Eigen::MatrixXd;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstraintModels = PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(pin::RigidConstraintModel);
using ConstraintDatas = PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(pin::RigidConstraintData);
using bench::do_not_optimize;
using bench::fail;
using bench::State;

namespace {

/// CG outputs must equal plain Pinocchio's to this (relative to max(1, max |plain|)): the same
/// arithmetic in another order.
constexpr double CG_TOLERANCE = 1e-12;
/// States the check runs on.
constexpr std::size_t CHECK_STATES = 16;
/// Calibration: grow the call count until one run lasts this long, then scale it.
constexpr double CALIBRATION_NS = 0.5e6;

// The timer: this thread's CPU time, not wall time. On a shared machine a sub-batch is often
// descheduled for whole time slices; the thread's CPU clock does not advance meanwhile.
double thread_cpu_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

// The timer of the threaded column: wall-clock time (the threads' CPU would add up).
double wall_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

// ---------------------------------------------------------------------------------------------
// One loaded CppADCodeGen library: inputs x, outputs y.
struct CgFunction {
  std::unique_ptr<CppAD::cg::DynamicLib<double>> lib;
  std::unique_ptr<CppAD::cg::GenericModel<double>> fun;
  VectorXd x, y;
  void eval() {
    fun->ForwardZero(CppAD::cg::ArrayView<const double>(x.data(), std::size_t(x.size())),
                     CppAD::cg::ArrayView<double>(y.data(), std::size_t(y.size())));
  }
};

// The outputs a call leaves behind (plain: in `data`; CG: unpacked here).
struct Outputs {
  VectorXd vec;
  MatrixXd a, b, c;  // M or M⁻¹ or J in `a`; derivatives: the three blocks
};

void pack(VectorXd& x, std::initializer_list<const VectorXd*> parts) {
  Eigen::Index at = 0;
  for (const VectorXd* p : parts) {
    x.segment(at, p->size()) = *p;
    at += p->size();
  }
}

void unpack_upper(const VectorXd& y, MatrixXd& m) {
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = i; j < m.cols(); ++j) m(i, j) = y[k++];
}

void unpack_blocks(const VectorXd& y, Outputs& o) {
  const Eigen::Index nv = o.a.rows(), nn = nv * nv;
  o.a = Eigen::Map<const RowMatrixXd>(y.data(), nv, nv);
  o.b = Eigen::Map<const RowMatrixXd>(y.data() + nn, nv, nv);
  o.c = Eigen::Map<const RowMatrixXd>(y.data() + 2 * nn, nv, nv);
}

// ---------------------------------------------------------------------------------------------
// The benchmark's functions, resolved from their names once per request (no string compare in
// the timed loops).
enum class Fn { Tau, M, Qdd, Minv, J, DTau, DQdd, Cd, DCd };
constexpr int FN_COUNT = 9;
const char* const FN_NAMES[FN_COUNT] = {
    "inverse_dynamics", "mass_matrix",         "forward_dynamics",
    "mass_matrix_inverse", "jacobian",         "rnea_derivatives",
    "aba_derivatives",  "constraint_dynamics", "constraint_dynamics_derivatives"};

bool parse_fn(const std::string& name, Fn& f) {
  for (int i = 0; i < FN_COUNT; ++i)
    if (name == FN_NAMES[i]) {
      f = static_cast<Fn>(i);
      return true;
    }
  return false;
}

// One call on state s, plain and CG, for every function.
struct Bench {
  Model model;
  Data data;
  pin::FrameIndex tip;
  std::vector<State> states;
  CgFunction cg[FN_COUNT];
  Outputs out[FN_COUNT];  // where each function's call leaves its outputs
  // Pinocchio's own batching: the pool (one Model and Data per thread) and every state as a
  // column of q, v, a, tau; results into `batch_out`.
  std::unique_ptr<pin::ModelPool> pool;
  std::size_t threads = 2;
  MatrixXd batch_q, batch_v, batch_a, batch_tau, batch_out;
  // The constraint set of the constrained-dynamics rows (--contacts; empty without it).
  ConstraintModels contacts;
  ConstraintDatas contact_datas;
  pin::ProximalSettings prox;  // the default: mu = 0, one iteration (the exact solve)

  // --contacts KIND:REFERENCE:FRAME,...: one constraint with the world per frame.
  void make_contacts(const std::string& spec) {
    const auto a = spec.find(':'), b = spec.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos)
      fail("--contacts: expected KIND:REFERENCE:FRAME,..., got '" + spec + "'");
    const std::string kind = spec.substr(0, a), reference = spec.substr(a + 1, b - a - 1);
    if (kind != "3D" && kind != "6D") fail("--contacts: KIND is 3D or 6D, got '" + kind + "'");
    if (reference != "LOCAL" && reference != "LOCAL_WORLD_ALIGNED")
      fail("--contacts: REFERENCE is LOCAL or LOCAL_WORLD_ALIGNED, got '" + reference + "'");
    const auto type = kind == "3D" ? pin::CONTACT_3D : pin::CONTACT_6D;
    const auto frame = reference == "LOCAL" ? pin::LOCAL : pin::LOCAL_WORLD_ALIGNED;
    std::istringstream names(spec.substr(b + 1));
    for (std::string name; std::getline(names, name, ',');) {
      if (!model.existFrame(name)) fail("--contacts: no frame '" + name + "'");
      const pin::Frame& f = model.frames[model.getFrameId(name)];
      contacts.emplace_back(type, model, f.parentJoint, f.placement, frame);
      contact_datas.emplace_back(contacts.back());
    }
    if (contacts.empty()) fail("--contacts: no frame in '" + spec + "'");
    pin::initConstraintDynamics(model, data, contacts, contact_datas);
  }

  // The constrained dynamics at s (and its derivatives with `derivatives`).
  void constrained(const State& s, bool derivatives) {
    if (contacts.empty()) fail("constraint_dynamics: no --contacts");
    pin::constraintDynamics(model, data, s.q, s.v, s.tau, contacts, contact_datas, prox);
    if (derivatives)
      pin::computeConstraintDynamicsDerivatives(model, data, contacts, contact_datas, prox);
  }

  void make_pool(std::size_t t) {
    threads = t;
    pool = std::make_unique<pin::ModelPool>(model, t);
    const Eigen::Index n = Eigen::Index(states.size());
    batch_q.resize(model.nq, n);
    batch_v.resize(model.nv, n);
    batch_a.resize(model.nv, n);
    batch_tau.resize(model.nv, n);
    batch_out.resize(model.nv, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const State& s = states[std::size_t(k)];
      batch_q.col(k) = s.q, batch_v.col(k) = s.v, batch_a.col(k) = s.a, batch_tau.col(k) = s.tau;
    }
  }

  // One batched call over every state; false for a function Pinocchio does not batch.
  static bool batched(Fn f) { return f == Fn::Tau || f == Fn::Qdd; }
  void parallel(Fn f) {
    if (f == Fn::Tau) pin::rneaInParallel(threads, *pool, batch_q, batch_v, batch_a, batch_out);
    else pin::abaInParallel(threads, *pool, batch_q, batch_v, batch_tau, batch_out);
    do_not_optimize(batch_out);
  }

  void plain(Fn f, const State& s) {
    switch (f) {
      case Fn::Tau: do_not_optimize(pin::rnea(model, data, s.q, s.v, s.a)); break;
      case Fn::M: do_not_optimize(pin::crba(model, data, s.q)); break;
      case Fn::Qdd: do_not_optimize(pin::aba(model, data, s.q, s.v, s.tau)); break;
      case Fn::Minv: do_not_optimize(pin::computeMinverse(model, data, s.q)); break;
      case Fn::J: {
        MatrixXd& J = out[int(Fn::J)].a;
        pin::computeFrameJacobian(model, data, s.q, tip, pin::LOCAL_WORLD_ALIGNED, J);
        do_not_optimize(J);
        break;
      }
      case Fn::DTau:
        pin::computeRNEADerivatives(model, data, s.q, s.v, s.a);
        do_not_optimize(data.dtau_dq);
        break;
      case Fn::DQdd:
        pin::computeABADerivatives(model, data, s.q, s.v, s.tau);
        do_not_optimize(data.ddq_dq);
        break;
      case Fn::Cd:
        constrained(s, false);
        do_not_optimize(data.ddq);
        do_not_optimize(data.lambda_c);
        break;
      case Fn::DCd:
        constrained(s, true);
        do_not_optimize(data.ddq_dq);
        do_not_optimize(data.dlambda_dq);
        break;
    }
  }

  void generated(Fn f, const State& s) {
    CgFunction& c = cg[int(f)];
    Outputs& o = out[int(f)];
    switch (f) {
      case Fn::Tau: case Fn::DTau: pack(c.x, {&s.q, &s.v, &s.a}); break;
      case Fn::Qdd: case Fn::DQdd: pack(c.x, {&s.q, &s.v, &s.tau}); break;
      case Fn::M: case Fn::Minv: case Fn::J: pack(c.x, {&s.q}); break;
      case Fn::Cd: case Fn::DCd: fail("no CppADCodeGen library of the constrained dynamics");
    }
    c.eval();
    switch (f) {
      case Fn::Tau: case Fn::Qdd: o.vec = c.y; break;
      case Fn::M: case Fn::Minv: unpack_upper(c.y, o.a); break;
      case Fn::J: o.a = Eigen::Map<const MatrixXd>(c.y.data(), 6, model.nv); break;
      case Fn::DTau: case Fn::DQdd: unpack_blocks(c.y, o); break;
      case Fn::Cd: case Fn::DCd: break;
    }
    do_not_optimize(o);
  }

  // Sized once, so that no timed call allocates.
  void size_outputs() {
    const Eigen::Index nv = model.nv;
    for (int i = 0; i < FN_COUNT; ++i) {
      out[i].vec = VectorXd::Zero(nv);
      out[i].a = MatrixXd::Zero(static_cast<Fn>(i) == Fn::J ? 6 : nv, nv);
      out[i].b = out[i].c = MatrixXd::Zero(nv, nv);
    }
  }
};

// Plain Pinocchio's outputs of `f` after `plain(f, s)`, in the CG layout's terms.
Outputs plain_outputs(Bench& b, Fn f) {
  Outputs o;
  const Data& d = b.data;
  switch (f) {
    case Fn::Tau: o.vec = d.tau; break;
    case Fn::Qdd: o.vec = d.ddq; break;
    case Fn::M: o.a = d.M; break;
    case Fn::Minv: o.a = d.Minv; break;
    case Fn::J: o.a = b.out[int(Fn::J)].a; break;
    case Fn::DTau: o.a = d.dtau_dq; o.b = d.dtau_dv; o.c = d.M; break;
    case Fn::DQdd: o.a = d.ddq_dq; o.b = d.ddq_dv; o.c = d.Minv; break;
    case Fn::Cd: case Fn::DCd: break;  // no CG library to check (answered by `check`)
  }
  return o;
}

// max |x - y| / max(1, max |y|); `upper` compares the upper triangle only (Pinocchio's crba,
// computeMinverse and the derivatives' M / M⁻¹ blocks leave the lower one unspecified).
double rel_error(const MatrixXd& x, const MatrixXd& y, bool upper) {
  if (x.rows() != y.rows() || x.cols() != y.cols()) return INFINITY;
  double e = 0, s = 1;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = upper ? i : 0; j < x.cols(); ++j) {
      e = std::max(e, std::abs(x(i, j) - y(i, j)));
      s = std::max(s, std::abs(y(i, j)));
    }
  return e / s;
}

double check_function(Bench& b, Fn f) {
  const bool vec = f == Fn::Tau || f == Fn::Qdd;
  const bool upper = f == Fn::M || f == Fn::Minv;
  const bool blocks = f == Fn::DTau || f == Fn::DQdd;
  double worst = 0;
  for (std::size_t k = 0; k < std::min(CHECK_STATES, b.states.size()); ++k) {
    b.plain(f, b.states[k]);
    const Outputs p = plain_outputs(b, f);
    b.generated(f, b.states[k]);
    const Outputs& g = b.out[int(f)];
    if (vec) worst = std::max(worst, rel_error(g.vec, p.vec, false));
    else worst = std::max(worst, rel_error(g.a, p.a, upper));
    if (blocks) {
      worst = std::max(worst, rel_error(g.b, p.b, false));
      worst = std::max(worst, rel_error(g.c, p.c, true));
    }
  }
  return worst;
}

// ---------------------------------------------------------------------------------------------
// The CG libraries: generated once into the cache directory, loaded on every run.
struct Generation {
  std::vector<bench::CgLibrary> libs;
  bool generated_now = false;
};

bool file_exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::vector<std::string> split_flags(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> v;
  for (std::string w; in >> w;) v.push_back(w);
  return v;
}

// What the cached libraries were generated from: the gcc flags and the URDF's size and mtime.
std::string cache_key(const std::string& flags, const std::string& urdf) {
  struct stat st {};
  ::stat(urdf.c_str(), &st);
  return flags + " | " + urdf + " " + std::to_string(st.st_size) + " " +
         std::to_string(static_cast<long long>(st.st_mtime));
}

// DIR/generation.txt: the cache key on the first line, then `function tape_s build_s` per
// library.
Generation ensure_libraries(const Model& model, pin::FrameIndex tip, const std::string& dir,
                            const std::string& flags, const std::string& key) {
  const std::string record = dir + "/generation.txt";
  Generation g;
  g.libs = bench::cg_libraries(model, tip, dir);
  std::ifstream in(record);
  std::string first;
  bool cached = in && std::getline(in, first) && first == key;
  for (const auto& l : g.libs) cached = cached && file_exists(l.path);
  if (cached) {
    std::string f;
    double t, c;
    while (in >> f >> t >> c)
      for (auto& l : g.libs)
        if (l.function == f) l.tape_s = t, l.build_s = c;
    return g;
  }
  std::cerr << "harness-paired: generating the CppADCodeGen libraries of " << model.name
            << " in " << dir << " (gcc " << flags << ")" << std::endl;
  g.libs = bench::cg_generate(model, tip, dir, split_flags(flags));
  g.generated_now = true;
  std::ofstream outf(record);
  outf << key << "\n";
  for (const auto& l : g.libs) outf << l.function << " " << l.tape_s << " " << l.build_s << "\n";
  return g;
}

void load_libraries(Bench& b, const Generation& g) {
  for (const auto& l : g.libs) {
    CgFunction c;
    try {
      c.lib = std::make_unique<CppAD::cg::LinuxDynamicLib<double>>(l.path);
      c.fun = c.lib->model(l.symbol);
    } catch (const std::exception& e) {
      fail("cannot load " + l.path + ": " + e.what());
    }
    if (!c.fun) fail("no model '" + l.symbol + "' in " + l.path);
    c.x = VectorXd::Zero(Eigen::Index(c.fun->Domain()));
    c.y = VectorXd::Zero(Eigen::Index(c.fun->Range()));
    Fn f;
    if (!parse_fn(l.function, f)) fail("no benchmark function '" + l.function + "'");
    b.cg[int(f)] = std::move(c);
  }
}

// ---------------------------------------------------------------------------------------------
// Timing windows.
struct Column {
  long n = 0;  // calls per sub-batch, calibrated at the first window
};

template <typename Body>
double run(long n, int n_states, double (*clock)(), Body&& body) {
  const double t0 = clock();
  int k = 0;
  for (long i = 0; i < n; ++i) {
    body(k);
    if (++k == n_states) k = 0;
  }
  return clock() - t0;
}

// `clock`: the thread's CPU time, or wall time for the threaded column.
template <typename Body>
double window(Column& col, double ms, int sub, int n_states, Body&& body,
              double (*clock)() = thread_cpu_ns) {
  const double target_ns = ms * 1e6 / sub;
  if (col.n == 0) {
    long n = 16;
    double t = run(n, n_states, clock, body);
    while (t < CALIBRATION_NS && n < (1L << 40)) {
      n *= 4;
      t = run(n, n_states, clock, body);
    }
    col.n = std::max(1L, static_cast<long>(n * target_ns / t));
  }
  std::vector<double> per_call;
  for (int i = 0; i < sub; ++i) per_call.push_back(run(col.n, n_states, clock, body) / col.n);
  std::sort(per_call.begin(), per_call.end());
  const std::size_t m = per_call.size();
  return (m % 2) ? per_call[m / 2] : 0.5 * (per_call[m / 2 - 1] + per_call[m / 2]);
}

template <typename Derived>
void print_row_major(const Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) std::printf(" %.17g", m(i, j));
}

// `check FUNCTION X...`: one untimed constrained-dynamics call at the state X (q, v, tau), its
// results on one line (see the header).
void check(Bench& b, std::istringstream& in) {
  std::string f;
  Fn fn;
  if (!(in >> f) || !parse_fn(f, fn) || (fn != Fn::Cd && fn != Fn::DCd))
    fail("check: expected constraint_dynamics or constraint_dynamics_derivatives, got '" + f +
         "'");
  State s;
  s.q.resize(b.model.nq);
  s.v.resize(b.model.nv);
  s.tau.resize(b.model.nv);
  for (VectorXd* x : {&s.q, &s.v, &s.tau})
    for (Eigen::Index i = 0; i < x->size(); ++i)
      if (!(in >> (*x)[i])) fail("check: expected nq + 2 nv numbers");
  b.constrained(s, fn == Fn::DCd);
  const Data& d = b.data;
  if (fn == Fn::Cd) {
    for (const VectorXd* x : {&d.ddq, &d.lambda_c})
      for (Eigen::Index i = 0; i < x->size(); ++i) std::printf(" %.17g", (*x)[i]);
  } else {
    print_row_major(d.ddq_dq), print_row_major(d.ddq_dv), print_row_major(d.ddq_dtau);
    print_row_major(d.dlambda_dq), print_row_major(d.dlambda_dv), print_row_major(d.dlambda_dtau);
  }
  std::printf("\n");
  std::fflush(stdout);
}

// One request line; returns false on `quit` or end of input.
bool serve_one(Bench& b, std::map<std::string, Column>& cols, const std::string& line) {
  std::istringstream in(line);
  std::string verb, column, f;
  double ms = 0;
  int sub = 0;
  in >> verb;
  if (verb.empty()) return true;
  if (verb == "quit") return false;
  if (verb == "check") {
    check(b, in);
    return true;
  }
  if (verb != "window" || !(in >> column >> f >> ms >> sub) || ms <= 0 || sub <= 0)
    fail("bad request '" + line + "' (expected: window COLUMN FUNCTION MS SUB, or check)");
  Fn fn;
  if (!parse_fn(f, fn)) fail("unknown function '" + f + "'");
  const int ns = static_cast<int>(b.states.size());
  Column& col = cols[column + "/" + f];
  double t = 0;
  if (column == "pinocchio") {
    t = window(col, ms, sub, ns, [&](int k) { b.plain(fn, b.states[k]); });
  } else if (column == "pinocchio_cg") {
    if (!b.cg[int(fn)].fun) fail("no CppADCodeGen library of '" + f + "' (--no-cg?)");
    t = window(col, ms, sub, ns, [&](int k) { b.generated(fn, b.states[k]); });
  } else if (column == "pinocchio_par") {
    if (!Bench::batched(fn)) {
      std::printf("-\n");
      std::fflush(stdout);
      return true;
    }
    // Calls of `ns` states each; the window is sized in calls, answered per state.
    t = window(col, ms, sub, 1, [&](int) { b.parallel(fn); }, wall_ns) / ns;
  } else {
    fail("unknown column '" + column + "' (pinocchio, pinocchio_cg, pinocchio_par)");
  }
  std::printf("%.6g\n", t);
  std::fflush(stdout);
  return true;
}

// ---------------------------------------------------------------------------------------------
struct Options {
  std::string urdf, tip, cache, contacts;
  std::string cg_flags = "-O3 -march=native";
  int n_states = 256;
  int threads = 2;
  std::uint64_t seed = 42;
  bool generate_only = false;
  bool floating_base = false;
  bool no_cg = false;
};

Options parse_args(int argc, char** argv) {
  Options o;
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--cache") o.cache = value();
    else if (a == "--cg-flags") o.cg_flags = value();
    else if (a == "--states") o.n_states = std::atoi(value().c_str());
    else if (a == "--seed") o.seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--threads") o.threads = std::atoi(value().c_str());
    else if (a == "--generate-only") o.generate_only = true;
    else if (a == "--floating-base") o.floating_base = true;
    else if (a == "--no-cg") o.no_cg = true;
    else if (a == "--contacts") o.contacts = value();
    else if (!a.empty() && a[0] == '-') fail("unknown option '" + a + "'");
    else pos.push_back(a);
  }
  if (pos.size() != 2 || o.cache.empty())
    fail("usage: harness-paired URDF TIP --cache DIR [--cg-flags FLAGS] [--states S] "
         "[--seed K] [--threads T] [--generate-only] [--floating-base] [--no-cg] "
         "[--contacts KIND:REFERENCE:FRAME,...]");
  if (o.n_states <= 0) fail("--states must be positive");
  if (o.threads <= 0) fail("--threads must be positive");
  if (split_flags(o.cg_flags).empty()) fail("--cg-flags is empty");
  o.urdf = pos[0];
  o.tip = pos[1];
  return o;
}

std::string ready_json(const Bench& b, const Options& o, const Generation& g,
                       const std::map<std::string, double>& errors) {
  std::ostringstream j;
  j.precision(6);
  j << "{\"robot\": \"" << b.model.name << "\", \"nq\": " << b.model.nq
    << ", \"nv\": " << b.model.nv << ", \"pinocchio_version\": \"" << PINOCCHIO_VERSION
    << "\", \"cxxflags\": \"" << HARNESS_CXXFLAGS << "\", \"cg_flags\": \"" << o.cg_flags
    << "\", \"generated_now\": " << (g.generated_now ? "true" : "false")
    << ", \"states\": " << b.states.size() << ", \"threads\": " << b.threads
    << ", \"contacts\": \"" << o.contacts << "\", \"joint_names\": [";
  // The joints after the universe (and the free flyer): the driver's permutation to dynctl's
  // order.
  const char* sep = "";
  for (pin::JointIndex i = 1; i < b.model.joints.size(); ++i)
    if (b.model.joints[i].nv() == 1) j << sep << "\"" << b.model.names[i] << "\"", sep = ", ";
  j << "], \"libraries\": {";
  for (std::size_t i = 0; i < g.libs.size(); ++i)
    j << (i ? ", " : "") << "\"" << g.libs[i].function << "\": {\"tape_s\": " << g.libs[i].tape_s
      << ", \"build_s\": " << g.libs[i].build_s << "}";
  j << "}, \"cg_vs_plain\": {";
  std::size_t i = 0;
  for (const auto& [f, e] : errors) j << (i++ ? ", " : "") << "\"" << f << "\": " << e;
  j << "}}";
  return j.str();
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse_args(argc, argv);
  Bench b;
  bench::load_model(opt.urdf, opt.floating_base, b.model);
  if (!b.model.existFrame(opt.tip)) fail("no frame '" + opt.tip + "' in '" + opt.urdf + "'");
  b.tip = b.model.getFrameId(opt.tip);
  b.data = Data(b.model);
  b.states = bench::draw_states(b.model, opt.n_states, opt.seed);
  b.size_outputs();
  if (!opt.contacts.empty()) b.make_contacts(opt.contacts);

  ::mkdir(opt.cache.c_str(), 0755);
  Generation g;
  if (!opt.no_cg) {
    try {
      g = ensure_libraries(b.model, b.tip, opt.cache, opt.cg_flags,
                           cache_key(opt.cg_flags, opt.urdf));
    } catch (const std::exception& e) {
      fail(std::string("CppADCodeGen generation failed: ") + e.what());
    }
    load_libraries(b, g);
  }

  std::map<std::string, double> errors;
  bool ok = true;
  for (const auto& l : g.libs) {
    Fn f;
    parse_fn(l.function, f);  // load_libraries checked the name
    const double e = check_function(b, f);
    errors[l.function] = e;
    if (!(e <= CG_TOLERANCE)) {
      std::cerr << "harness-paired: " << l.function << ": CG differs from plain Pinocchio by "
                << e << " (> " << CG_TOLERANCE << ")" << std::endl;
      ok = false;
    }
  }
  std::printf("ready %s\n", ready_json(b, opt, g, errors).c_str());
  std::fflush(stdout);
  if (!ok) return 3;
  if (opt.generate_only) return 0;

  b.size_outputs();
  b.make_pool(std::size_t(opt.threads));
  std::map<std::string, Column> cols;
  for (std::string line; std::getline(std::cin, line);)
    if (!serve_one(b, cols, line)) break;
  return 0;
}
