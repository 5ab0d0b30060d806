// Pinocchio + CppADCodeGen: tapes Pinocchio's algorithms on CppAD::cg::CG<double>, writes C and
// compiles it into one shared library per function (cg_generate.cpp, its own translation unit
// built at -O1: taping runs once, and that file holds all of the heavy template code).
#pragma once

#include <pinocchio/multibody/model.hpp>

#include <string>
#include <vector>

namespace bench {

// One generated library: `function` is the column name the paired harness uses
// (inverse_dynamics, mass_matrix, ...), `symbol` the model name inside the library.
struct CgLibrary {
  std::string function;
  std::string symbol;
  std::string path;
  double tape_s = 0;   // taping the algorithm on CG<double> and optimising the tape
  double build_s = 0;  // writing the C source and compiling it with gcc
};

// The libraries of every generator, in `dir` (created by the caller). `cflags` is the list of
// gcc flags, one argument each (Pinocchio's own compileLib passes its option string as ONE
// argument, so "-O3 -march=native" would reach gcc as a single bogus flag).
std::vector<CgLibrary> cg_generate(const pinocchio::Model& model, pinocchio::FrameIndex tip,
                                   const std::string& dir, const std::vector<std::string>& cflags);

// The (function, symbol, file name) of every generator, without generating anything.
std::vector<CgLibrary> cg_libraries(const pinocchio::Model& model, pinocchio::FrameIndex tip,
                                    const std::string& dir);

}  // namespace bench
