#pragma once
/// \file measures.hpp
/// Controller-level measures (the checks of a learned controller; docs/glossary.md), one header
/// each by what it measures; this header includes all three:
/// - period_meter.hpp: the CPG period measured from the CPG signal itself (independent of a);
/// - peak_tracker.hpp: the leg outputs' peak (lift-off) timing;
/// - evaluation.hpp: the evaluation of a learning run, and the blow-up check.

#include "gaitgen/core/evaluation.hpp"
#include "gaitgen/core/peak_tracker.hpp"
#include "gaitgen/core/period_meter.hpp"
