#include "gaitgen/world/trace_csv.hpp"

#include <fmt/format.h>

#include <iterator>

namespace gaitgen::world {

std::string TraceCsvHeader() {
  std::string h = "t,x,y,z,roll,pitch,yaw";
  for (int i = 1; i <= kLegs; ++i)
    for (const char* j : {"coxa", "femur", "tibia"}) h += fmt::format(",q{}_{}", i, j);
  for (const char* what : {"contact", "trigger", "swing"})
    for (int i = 1; i <= kLegs; ++i) h += fmt::format(",{}{}", what, i);
  h += ",a,phase_estimate";
  for (int i = 1; i <= kLegs; ++i) h += fmt::format(",load{}", i);
  return h + ",stability_margin\n";
}

void AppendTraceCsv(std::string& out, const TraceRow& r) {
  auto it = std::back_inserter(out);
  fmt::format_to(it, "{:.4f},{:.6f},{:.6f},{:.6f},{:.5f},{:.5f},{:.5f}", r.t, r.body.position.x(), r.body.position.y(),
                 r.body.position.z(), r.body.roll, r.body.pitch, r.body.yaw);
  for (double q : r.joints) fmt::format_to(it, ",{:.5f}", q);
  for (std::uint8_t bits : {r.contacts, r.triggers, r.swinging})
    for (int i = 0; i < kLegs; ++i) fmt::format_to(it, ",{}", (bits >> i) & 1);
  fmt::format_to(it, ",{:.6g},{:.5f}", r.a, r.phase_estimate);
  for (int i = 0; i < kLegs; ++i) fmt::format_to(it, ",{}", (r.load >> i) & 1);
  fmt::format_to(it, ",{:.5f}\n", r.stability_margin);
}

}  // namespace gaitgen::world
