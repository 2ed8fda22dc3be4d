#pragma once
/// \file input_limits.hpp
/// Bounds on inputs that more than one front end reads: the command line (`gaitgen learn`), the
/// Python module and the robustness suite parser each check against the one constant here, so a
/// value one of them accepts is accepted by all.

namespace gaitgen::io {

/// Largest half width R of a random CPG start (`--random-cpg-state R`, Python's
/// `random_cpg_state`, a suite's `random_cpg_state`). The CPG's state is meant to stay far below
/// it: 1e6 is the bound beyond which a controller state counts as blown up (`IsFiniteSnapshot`'s
/// limit in lib/core evaluation.hpp, also the suite's bound on kicks), and an offset of 1e308
/// started the CPG at infinity, every output NaN with no error.
inline constexpr double kMaxRandomCpgState = 1e6;

}  // namespace gaitgen::io
