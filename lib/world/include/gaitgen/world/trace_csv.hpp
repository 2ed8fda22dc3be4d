#pragma once
/// \file trace_csv.hpp
/// A walk's trace as CSV (one row per TraceRow): t, body x y z (m), roll pitch yaw (rad), the 18
/// joint angles q<leg>_<coxa|femur|tibia> (rad), contact<leg>, trigger<leg>, swing<leg> (0/1)
/// and the controller's a and φ̂. Legs are numbered 1..6 as in the paper. Enough for a gait
/// diagram (contact bars per leg) and the body's path.

#include <string>

#include "gaitgen/world/walker.hpp"

namespace gaitgen::world {

/// The header line (with its newline).
std::string TraceCsvHeader();

/// Appends `row` as one CSV line to `out`.
void AppendTraceCsv(std::string& out, const TraceRow& row);

/// A TraceSink that collects the CSV text in memory (written out at the end, atomically).
class CsvTraceSink : public TraceSink {
 public:
  CsvTraceSink() : text_(TraceCsvHeader()) {}
  void Write(const TraceRow& row) override { AppendTraceCsv(text_, row); }
  /// The whole CSV so far.
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

}  // namespace gaitgen::world
