// The embedded lifting2017 strengths equal the published file's numbers.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "model/torque_muscle_data.hpp"

namespace bodytwin {
namespace {

TEST(MuscleData, Lifting2017StrengthsMatchThePublishedFile) {
  std::ifstream in(std::string(BODYTWIN_DATA_DIR) + "/muscles/lifting2017_muscleProperties.csv");
  ASSERT_TRUE(in.good());
  std::string line;
  std::getline(in, line);  // header
  std::map<int, std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(s, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 11u) << line;
    rows[static_cast<int>(v[0])] = v;
  }
  const std::map<int, std::string> joint = {{12, "lumbar"},   {13, "thoracic"}, {14, "neck"},
                                            {15, "shoulder"}, {16, "elbow"},    {17, "wrist"}};
  for (const auto& [idx, name] : joint) {
    ASSERT_TRUE(rows.count(idx)) << idx;
    const auto& r = rows[idx];
    const TorqueMuscleParams e = muscle_from_data_set("lifting2017", name + "_extension", 0, 0);
    const TorqueMuscleParams f = muscle_from_data_set("lifting2017", name + "_flexion", 0, 0);
    EXPECT_DOUBLE_EQ(e.tau_iso, r[5]) << name;
    EXPECT_DOUBLE_EQ(e.omega_max, r[6]) << name;
    EXPECT_DOUBLE_EQ(f.tau_iso, r[9]) << name;
    EXPECT_DOUBLE_EQ(f.omega_max, r[10]) << name;
  }
  // The leg rows are the Gymnast set's (the hip extensor was rescaled there).
  EXPECT_DOUBLE_EQ(rows[7][5], muscle_from_data_set("gymnast", "knee_extension", 0, 0).tau_iso);
  EXPECT_DOUBLE_EQ(rows[8][9], muscle_from_data_set("gymnast", "ankle_flexion", 0, 0).tau_iso);
  // Gymnast lumbar: τiso from the reference, ωmax from lifting2017.
  EXPECT_DOUBLE_EQ(muscle_from_data_set("gymnast", "lumbar_extension", 0, 0).tau_iso, 687.864);
  EXPECT_DOUBLE_EQ(muscle_from_data_set("gymnast", "lumbar_extension", 0, 0).omega_max, rows[12][6]);
}

}  // namespace
}  // namespace bodytwin
