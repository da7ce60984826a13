// The files `bodytwin scale` writes: URDF that reloads with identical
// kinematics and inertia, segment tables and the scaling report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "calib/scaling_export.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/crba.hpp"
#include "model/kinematics.hpp"
#include "model/rnea.hpp"
#include "model/urdf.hpp"
#include "scaling_fixture.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;
using Eigen::Vector3d;

namespace {
struct Written {
  SubjectDescription subject;
  ScaledSubject scaled;
  std::string dir;
};

Written write_synthetic(const std::string& name) {
  const auto person = bodytwin::testing::synthetic_person(1.72, 66.0, Sex::Female);
  Written w;
  w.subject =
      parse_subject(bodytwin::testing::synthetic_subject_yaml(1.72, 66.0, "female", bodytwin::testing::kExactLandmarks,
                                                              bodytwin::testing::kTemplateSegments),
                    "subject.yaml", ".");
  w.scaled = scale_subject(w.subject, person.markers);
  w.dir = std::string(BODYTWIN_TEST_TMP) + "/" + name;
  std::filesystem::remove_all(w.dir);
  write_scaling_outputs(w.subject, w.scaled, w.dir);
  return w;
}

std::vector<std::vector<std::string>> read_csv_rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_file(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"')
        cell += '"', ++i;
      else if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        cells.push_back(cell), cell.clear();
      else
        cell += c;
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}
}  // namespace

TEST(ScalingExport, UrdfReloadsWithIdenticalDynamics) {
  const Written w = write_synthetic("scale_export_urdf");
  const Model& a = w.scaled.model;
  const Model b = load_urdf(w.dir + "/model.urdf");
  ASSERT_EQ(a.nv(), b.nv());
  EXPECT_EQ(a.dof_name, b.dof_name);
  EXPECT_NEAR(b.total_mass(), 66.0, 1e-12);
  for (int i = 0; i < a.nv(); ++i) {
    EXPECT_NEAR(a.I[i].m, b.I[i].m, 1e-12) << a.body_name[i];
    EXPECT_LT((a.I[i].h - b.I[i].h).norm(), 1e-12) << a.body_name[i];
    EXPECT_LT((a.I[i].I - b.I[i].I).norm(), 1e-12) << a.body_name[i];
  }
  ASSERT_EQ(a.markers.size(), b.markers.size());
  // Same marker positions and centre of mass at random poses.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  Data da(a), db(b);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(a.nv());
    for (int i = 0; i < a.nv(); ++i) q[i] = u(rng);
    forward_kinematics(a, da, q);
    forward_kinematics(b, db, q);
    for (const auto& mk : a.markers) {
      const auto& mb = b.markers[b.marker_index(mk.name)];
      EXPECT_LT((point_position(da, mk.body, mk.position) - point_position(db, mb.body, mb.position)).norm(), 1e-12)
          << mk.name;
    }
    EXPECT_LT((center_of_mass(a, da) - center_of_mass(b, db)).norm(), 1e-12);
    // Mass matrix and inverse dynamics (with gravity) agree.
    Eigen::VectorXd qd(a.nv()), qdd(a.nv());
    for (int i = 0; i < a.nv(); ++i) qd[i] = 2 * u(rng), qdd[i] = 5 * u(rng);
    const Eigen::MatrixXd Ma = crba(a, da, q), Mb = crba(b, db, q);
    EXPECT_LT((Ma - Mb).cwiseAbs().maxCoeff(), 1e-10);
    const Eigen::VectorXd ta = rnea(a, da, q, qd, qdd), tb = rnea(b, db, q, qd, qdd);
    EXPECT_LT((ta - tb).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(ScalingExport, SegmentTablesCarryValuesAndSources) {
  const Written w = write_synthetic("scale_export_tables");
  const auto rows = read_csv_rows(w.dir + "/segments.csv");
  ASSERT_EQ(rows.size(), 17u);  // header + 16 segments
  EXPECT_EQ(rows[0][0], "segment");
  EXPECT_EQ(rows[0].size(), 16u);
  double mass = 0;
  for (size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), 16u) << rows[r][0];
    mass += std::stod(rows[r][4]);
    EXPECT_NE(rows[r][15].find("De Leva 1996 Table 4"), std::string::npos);
  }
  EXPECT_NEAR(mass, 66.0, 1e-6);  // 10 significant digits per value
  const auto thigh = std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r[0] == "thigh_l"; });
  ASSERT_NE(thigh, rows.end());
  EXPECT_EQ((*thigh)[2], "yes");
  EXPECT_EQ((*thigh)[3], "hip to knee joint centre");
  EXPECT_EQ((*thigh)[14], "thigh HJC-KJC (female)");

  const auto j = nlohmann::json::parse(read_file(w.dir + "/segments.json"));
  ASSERT_EQ(j["segments"].size(), 16u);
  EXPECT_NEAR(j["total_mass_kg"].get<double>(), 66.0, 1e-12);
  const auto& shank = j["segments"][11];
  EXPECT_EQ(shank["segment"], "shank_l");
  EXPECT_EQ(shank["deleva_row"], "shank KJC-AJC (female)");
  EXPECT_NEAR(shank["mass_kg"]["value"].get<double>(), w.scaled.dims.inertial.at("shank_l").mass, 1e-15);
  EXPECT_EQ(shank["inertia_com_kgm2"]["value"].size(), 3u);
}

TEST(ScalingExport, ScalingReportListsFactorsSourcesAndDefaults) {
  const Written w = write_synthetic("scale_export_report");
  const auto j = nlohmann::json::parse(read_file(w.dir + "/scaling.json"));
  EXPECT_NEAR(j["factors"]["stature"]["value"].get<double>(), 1.72 / 1.735, 1e-12);
  EXPECT_NEAR(j["factors"]["mass"]["value"].get<double>(), 66.0 / 61.9, 1e-12);
  bool thigh = false;
  for (const auto& l : j["lengths"]) {
    EXPECT_FALSE(l["source"].get<std::string>().empty()) << l["name"];
    EXPECT_NEAR(l["scale_factor"].get<double>(), l["value_m"].get<double>() / l["reference_m"].get<double>(), 1e-12);
    if (l["name"] == "thigh_r") {
      thigh = true;
      EXPECT_TRUE(l["measured"].get<bool>());
      EXPECT_NEAR(l["reference_m"].get<double>(), 0.3685, 1e-12);  // De Leva female thigh
    }
  }
  EXPECT_TRUE(thigh);
  EXPECT_TRUE(j["default_segments"].empty());
  EXPECT_EQ(j["joint_centres"].size(), 12u);
  const auto markers = read_csv_rows(w.dir + "/markers.csv");
  EXPECT_EQ(markers.size(), 1u + w.scaled.markers.size());
  EXPECT_EQ(markers[0][1], "segment");
}

TEST(ScalingExport, RefusesToOverwriteAnInput) {
  Written w = write_synthetic("scale_export_inputs");
  w.subject.static_trial.file = w.dir + "/segments.csv";  // pretend the static trial lives there
  EXPECT_THROW(write_scaling_outputs(w.subject, w.scaled, w.dir), InputError);
}
