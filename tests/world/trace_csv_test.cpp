#include "gaitgen/world/trace_csv.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace gaitgen::world {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

TEST(TraceCsv, RowsHaveTheHeadersColumnsAndBitsPerLeg) {
  CsvTraceSink sink;
  TraceRow row;
  row.t = 1.25;
  row.body.position = Eigen::Vector3d(0.5, -0.1, 0.085);
  row.joints[3] = 0.7;  // leg 2 coxa
  row.contacts = 0b101101;
  row.triggers = 0b000010;
  row.swinging = 0b010010;
  sink.Write(row);
  std::stringstream text(sink.text());
  std::string header_line, row_line;
  std::getline(text, header_line);
  std::getline(text, row_line);
  const auto header = Split(header_line), cells = Split(row_line);
  ASSERT_EQ(header.size(), cells.size());
  EXPECT_EQ(header.size(), 7u + 18u + 18u + 2u + 6u + 1u);
  auto cell = [&](const std::string& name) {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return cells[k];
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  EXPECT_DOUBLE_EQ(std::stod(cell("t")), 1.25);
  EXPECT_DOUBLE_EQ(std::stod(cell("x")), 0.5);
  EXPECT_DOUBLE_EQ(std::stod(cell("q2_coxa")), 0.7);
  EXPECT_EQ(cell("contact1"), "1");
  EXPECT_EQ(cell("contact2"), "0");
  EXPECT_EQ(cell("contact6"), "1");
  EXPECT_EQ(cell("trigger2"), "1");
  EXPECT_EQ(cell("trigger1"), "0");
  EXPECT_EQ(cell("swing5"), "1");
}

}  // namespace
}  // namespace gaitgen::world
