// Pinocchio + CppADCodeGen generators (see cg_generate.hpp), as in Pinocchio's
// benchmark/timings-cg.cpp: CodeGenRNEA, CodeGenCRBA, CodeGenABA, CodeGenMinv,
// CodeGenRNEADerivatives, CodeGenABADerivatives, plus a frame-Jacobian generator (Pinocchio has
// none): computeFrameJacobian(LOCAL_WORLD_ALIGNED) taped the same way.
//
// Only the zero-order forward function (the value) is generated and timed: CodeGenRNEA and
// CodeGenABA would also generate CppAD's Jacobian by default, which the benchmark never calls
// and which multiplies ABA's C source and compile time.
#include <pinocchio/codegen/cppadcg.hpp>  // first: the CG scalar traits

#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/codegen/cppadcg-algo.hpp>

#include <chrono>
#include <stdexcept>
#include <utility>

#include "cg_generate.hpp"

namespace bench {
namespace {

using Base = pinocchio::CodeGenBase<double>;
using Model = pinocchio::Model;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The frame Jacobian J (6 x nv, column-major, rows [v; w] of the frame origin in the base frame).
struct CodeGenFrameJacobian : Base {
  CodeGenFrameJacobian(const Model& model, pinocchio::FrameIndex tip, const std::string& lib)
      : Base(model, model.nq, 6 * model.nv, "frame_jacobian", lib), tip(tip) {
    build_jacobian = false;
  }
  void buildMap() override {
    CppAD::Independent(ad_X);
    const ADConfigVectorType q = ad_X.head(ad_model.nq);
    ADData::Matrix6x J(6, ad_model.nv);
    J.setZero();
    pinocchio::computeFrameJacobian(ad_model, ad_data, q, tip, pinocchio::LOCAL_WORLD_ALIGNED, J);
    Eigen::Map<ADMatrixXs>(ad_Y.data(), 6, ad_model.nv) = J;
    ad_fun.Dependent(ad_X, ad_Y);
    ad_fun.optimize("no_compare_op");
  }
  pinocchio::FrameIndex tip;
};

// Access to a generator's protected parts: value only, compile with a flag list, library path.
template <typename G>
struct Generator : G {
  template <typename... Args>
  explicit Generator(Args&&... args) : G(std::forward<Args>(args)...) {
    this->build_jacobian = false;
  }
  std::string symbol() const { return this->function_name; }
  std::string path() const { return this->library_name + ".so"; }
  void compile(const std::vector<std::string>& cflags, const std::string& tmp) {
    CppAD::cg::GccCompiler<double> gcc("/usr/bin/gcc");
    gcc.setCompileFlags(cflags);
    std::vector<std::string> lib_flags = cflags;
    lib_flags.push_back("-shared");
    lib_flags.push_back("-rdynamic");
    gcc.setCompileLibFlags(lib_flags);
    gcc.setTemporaryFolder(tmp);
    this->dynamicLibManager_ptr->createDynamicLibrary(gcc, false);
  }
};

// What cg_generate and cg_libraries share: with `cflags` empty, nothing is generated.
struct Mode {
  std::vector<std::string> cflags;
  std::string tmp;
  bool generate() const { return !cflags.empty(); }
};

// One generator: constructed (cheap: the model cast to the AD scalar), then, when generating,
// taped (initLib) and compiled.
template <typename G, typename... Args>
CgLibrary one(const char* function, const Mode& mode, Args&&... args) {
  const auto t0 = Clock::now();
  Generator<G> g(std::forward<Args>(args)...);
  CgLibrary lib;
  lib.function = function;
  lib.symbol = g.symbol();
  lib.path = g.path();
  if (!mode.generate()) return lib;
  g.initLib();
  lib.tape_s = seconds_since(t0);
  const auto t1 = Clock::now();
  g.compile(mode.cflags, mode.tmp);
  lib.build_s = seconds_since(t1);
  return lib;
}

// Every generator; library names as Pinocchio's defaults (cg_<fn>_eval_<robot>.so) in `dir`.
std::vector<CgLibrary> all(const Model& m, pinocchio::FrameIndex tip, const std::string& dir,
                           const Mode& mode) {
  using namespace pinocchio;
  const std::string d = dir + "/";
  std::vector<CgLibrary> libs;
  libs.push_back(one<CodeGenRNEA<double>>("inverse_dynamics", mode, m, "rnea", d + "cg_rnea_eval"));
  libs.push_back(one<CodeGenCRBA<double>>("mass_matrix", mode, m, "crba", d + "cg_crba_eval"));
  libs.push_back(one<CodeGenABA<double>>("forward_dynamics", mode, m, "aba", d + "cg_aba_eval"));
  libs.push_back(
      one<CodeGenMinv<double>>("mass_matrix_inverse", mode, m, "minv", d + "cg_minv_eval"));
  libs.push_back(one<CodeGenFrameJacobian>("jacobian", mode, m, tip, d + "cg_frame_jacobian_eval"));
  libs.push_back(one<CodeGenRNEADerivatives<double>>("rnea_derivatives", mode, m, "partial_rnea",
                                                     d + "cg_partial_rnea_eval"));
  libs.push_back(one<CodeGenABADerivatives<double>>("aba_derivatives", mode, m, "partial_aba",
                                                    d + "cg_partial_aba_eval"));
  return libs;
}

}  // namespace

std::vector<CgLibrary> cg_generate(const Model& model, pinocchio::FrameIndex tip,
                                   const std::string& dir, const std::vector<std::string>& cflags) {
  if (cflags.empty()) throw std::invalid_argument("cg_generate: no compiler flags");
  return all(model, tip, dir, Mode{cflags, dir + "/cppadcg_tmp"});
}

std::vector<CgLibrary> cg_libraries(const Model& model, pinocchio::FrameIndex tip,
                                    const std::string& dir) {
  return all(model, tip, dir, Mode{});
}

}  // namespace bench
