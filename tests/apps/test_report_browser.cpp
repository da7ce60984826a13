// The sample subject's report in headless Chromium (Debian `chromium`, see
// scripts/install-deps): it renders without script errors, the 3D view draws
// the model, a screenshot is not blank, and nothing is fetched from a network;
// with a motion trial the 3D view plays its inverse kinematics.
#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "tests/support/cli_run.hpp"
#include "tests/support/pipeline_fixture.hpp"
#include "tests/support/png_read.hpp"

using bodytwin::testing::run_bodytwin;
using bodytwin::testing::slurp;

namespace {

std::string chromium_path() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

/// Runs headless Chromium on `url` with a fresh profile; `mode` is e.g.
/// "--dump-dom" or "--screenshot=FILE". Bounded by `timeout`. No network:
/// every host name resolves to nothing.
int run_chromium(const std::string& mode, const std::string& url, const std::string& work,
                 const std::string& stdout_file) {
  const std::string profile = work + "/profile_" + std::to_string(std::rand());
  const std::string cmd =
      "mkdir -p '" + profile + "' && timeout -k 10 120 '" + chromium_path() +
      "' --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync --disable-dev-shm-usage"
      " --host-resolver-rules='MAP * ~NOTFOUND' --user-data-dir='" +
      profile + "' --window-size=1200,1600 --virtual-time-budget=15000 " + mode + " '" + url + "' >'" + stdout_file +
      "' 2>'" + work + "/chromium.err'";
  const int rc = std::system(cmd.c_str());
  std::system(("rm -rf '" + profile + "'").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class ReportInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    subj_ = new bodytwin::testing::SubjectCopy(bodytwin::testing::copy_sample_subject("report_browser"));
    const auto r = run_bodytwin("run '" + subj_->yaml + "' -o '" + subj_->out + "' -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete subj_; }
  void SetUp() override {
    if (chromium_path().empty())
      FAIL() << "chromium not found: install it with scripts/install-deps (Debian package chromium)";
  }
  std::string report() const { return subj_->out + "/report/report.html"; }
  static bodytwin::testing::SubjectCopy* subj_;
};
bodytwin::testing::SubjectCopy* ReportInBrowser::subj_ = nullptr;

}  // namespace

TEST_F(ReportInBrowser, RendersWithoutScriptErrorsAndDrawsThe3DView) {
  const std::string dom_file = subj_->out + "/dom.html";
  ASSERT_EQ(run_chromium("--dump-dom", "file://" + report(), subj_->out, dom_file), 0)
      << slurp(subj_->out + "/chromium.err");
  const std::string dom = slurp(dom_file);
  ASSERT_NE(dom.find("</html>"), std::string::npos) << "no DOM dumped: " << slurp(subj_->out + "/chromium.err");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("<html[^>]*data-js-errors=\"(\\d+)\""))) << dom.substr(0, 400);
  EXPECT_EQ(m[1], "0") << "script errors: "
                       << (std::regex_search(dom, m, std::regex("id=\"js-errors\">([^<]*)<")) ? m[1].str() : "?");
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("<body[^>]*data-view3d=\"([a-z]+)\"")));
  EXPECT_EQ(m[1], "rendered");
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-view3d-pixels=\"(\\d+)\"")));
  EXPECT_GT(std::stoi(m[1]), 5000) << "the 3D canvas is (almost) empty";
  // The first view shows the whole person, head to feet.
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("<body[^>]*data-view3d-fits=\"([a-z]+)\"")));
  EXPECT_EQ(m[1], "yes");
  EXPECT_NE(dom.find("16 segments"), std::string::npos);
}

TEST_F(ReportInBrowser, ScreenshotIsNotBlank) {
  const std::string png = subj_->out + "/shot.png";
  std::remove(png.c_str());
  ASSERT_EQ(run_chromium("--screenshot='" + png + "'", "file://" + report(), subj_->out, subj_->out + "/shot.out"), 0)
      << slurp(subj_->out + "/chromium.err");
  const auto img = bodytwin::testing::decode_png(slurp(png));
  ASSERT_EQ(img.width, 1200);
  ASSERT_EQ(img.height, 1600);
  size_t non_white = 0;
  std::set<int> colours;
  for (size_t i = 0; i < img.rgb.size(); i += 3) {
    const int r = img.rgb[i], g = img.rgb[i + 1], b = img.rgb[i + 2];
    non_white += r + g + b < 3 * 245;
    colours.insert((r >> 4) << 8 | (g >> 4) << 4 | (b >> 4));
  }
  EXPECT_GT(non_white, img.rgb.size() / 3 / 10) << "less than 10 % of the page is drawn";
  EXPECT_GT(colours.size(), 30u) << "too few colours: text, tables and plots are missing";
  // The header bar (#24415f) spans the top of the page: the stylesheet applied.
  const size_t top = (10 * img.width + 600) * 3;
  EXPECT_NEAR(img.rgb[top], 0x24, 8);
  EXPECT_NEAR(img.rgb[top + 1], 0x41, 8);
  EXPECT_NEAR(img.rgb[top + 2], 0x5f, 8);
}

// The sample subject's MRI pelvis (3.73 kg) replaces De Leva's 6.70 kg: the
// other segments are rescaled (mri.total_mass: keep, the default) so the
// model still weighs the person's 60 kg, and the report says so, shows the
// model's total beside the mass, and flags the pelvis (44 % below its
// regression). With mri.total_mass: scan the model would weigh 57.03 kg and
// the subject table would warn (the scan test of tests/calib/test_mri_pipeline.cpp).
// Every title, label and legend entry of every figure lies inside its SVG, as
// Chromium lays the text out (a fixed legend position cut labels off). The
// check runs on a copy of the report with a measuring script appended.
TEST_F(ReportInBrowser, NoFigureTextIsCutOff) {
  std::string html = slurp(report());
  const std::string measure =
      "<script>(function(){document.querySelectorAll('details').forEach(function(d){d.open=true;});"
      "var bad=[],n=0;document.querySelectorAll('svg text').forEach(function(t){"
      "var s=t.ownerSVGElement,a=t.getBoundingClientRect(),b=s.getBoundingClientRect();if(!a.width)return;n++;"
      "if(a.left<b.left-1||a.right>b.right+1||a.top<b.top-1||a.bottom>b.bottom+1){"
      "var f=t.closest('figure');bad.push((f?f.dataset.src:'?')+': '+t.textContent);}});"
      "document.documentElement.dataset.svgTexts=n;document.documentElement.dataset.svgCut=bad.length;"
      "var p=document.createElement('pre');p.id='svg-cut';p.textContent=bad.join('\\n');"
      "document.body.appendChild(p);})();</script>";
  const auto end = html.rfind("</body>");
  ASSERT_NE(end, std::string::npos);
  html.insert(end, measure);
  const std::string copy = subj_->out + "/report/report_measured.html";
  std::ofstream(copy) << html;
  const std::string dom_file = subj_->out + "/dom_measured.html";
  ASSERT_EQ(run_chromium("--dump-dom", "file://" + copy, subj_->out, dom_file), 0)
      << slurp(subj_->out + "/chromium.err");
  const std::string dom = slurp(dom_file);
  std::smatch texts, cut, list;
  ASSERT_TRUE(std::regex_search(dom, texts, std::regex("data-svg-texts=\"(\\d+)\""))) << dom.substr(0, 400);
  EXPECT_GT(std::stoi(texts[1]), 300) << "too few figure texts measured: are the figures in the report?";
  ASSERT_TRUE(std::regex_search(dom, cut, std::regex("data-svg-cut=\"(\\d+)\"")));
  std::regex_search(dom, list, std::regex("id=\"svg-cut\">([^<]*)<"));
  EXPECT_EQ(cut[1], "0") << "texts outside their figure:\n" << (list.size() > 1 ? list[1].str() : "?");
}

TEST_F(ReportInBrowser, TheModelKeepsThePersonsMassAndFlagsTheScannedPelvis) {
  const std::string html = slurp(report());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(html, m, std::regex("<th>model total mass</th><td class=\"num\"[^>]*>([0-9.]+)<")));
  EXPECT_EQ(m[1], "60.00");
  EXPECT_EQ(html.find("warning: the model weighs"), std::string::npos);
  EXPECT_NE(html.find("Total mass kept (mri.total_mass: keep)"), std::string::npos);
  EXPECT_NE(html.find("warning: pelvis: the scan gives 3.729 kg, -44.37 % off the model's 6.702 kg"),
            std::string::npos);
}

TEST_F(ReportInBrowser, IsSelfContained) {
  const std::string html = slurp(report());
  // No resource is loaded from elsewhere: no external src/href, no module imports.
  EXPECT_FALSE(std::regex_search(html, std::regex("(src|href)\\s*=\\s*[\"']?(https?:)?//", std::regex::icase)));
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("Three.js Authors"), std::string::npos) << "three.js licence notice missing";
}

// walking5 with a motion trial: the report's 3D view poses the model in the
// IK frames. The distance it draws between model and measured markers in the
// first frame must be the IK's own RMS for that frame (marker_errors.csv):
// a DoF applied to the wrong joint, with the wrong sign or in the wrong
// units would move the drawn markers by centimetres. 0.2 mm: the playback
// rounds positions to 0.1 mm and angles to 1e-4 rad (0.1 mm at 1 m).
TEST(ReportMotionInBrowser, PlaysTheInverseKinematicsWithTheFittedPoses) {
  if (chromium_path().empty()) FAIL() << "chromium not found: install it with scripts/install-deps";
  const std::string dir = bodytwin::testing::scratch_dir("report_motion");
  const std::string yaml =
      bodytwin::testing::walking5_subject(dir, "motion_trials:\n  - file: " + std::string(BODYTWIN_DATA_DIR) +
                                                   "/c3d/walking5.c3d\n    frames: [600, 679]\n");
  const auto r = run_bodytwin("run '" + yaml + "' -o '" + dir + "/out' -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = slurp(dir + "/out/report/report.html");
  EXPECT_NE(html.find("<h2>Motion trials</h2>"), std::string::npos);
  for (const char* svg : {"angles.svg", "marker_errors.svg", "moments.svg"})
    EXPECT_NE(html.find(std::string("<figure data-src=\"motion/0_walking5.") + svg + "\"><svg"), std::string::npos)
        << svg;
  ASSERT_EQ(run_chromium("--dump-dom", "file://" + dir + "/out/report/report.html", dir, dir + "/dom.html"), 0)
      << slurp(dir + "/chromium.err");
  const std::string dom = slurp(dir + "/dom.html");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("<html[^>]*data-js-errors=\"(\\d+)\""))) << dom.substr(0, 400);
  EXPECT_EQ(m[1], "0") << (std::regex_search(dom, m, std::regex("id=\"js-errors\">([^<]*)<")) ? m[1].str() : "?");
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-view3d-frames=\"(\\d+)\""))) << dom.substr(0, 2000);
  EXPECT_EQ(m[1], "80");
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-view3d-frame-rms-mm=\"([0-9.]+)\"")));
  const double drawn_mm = std::stod(m[1]);
  std::istringstream errors(slurp(dir + "/out/motion/0_walking5.marker_errors.csv"));
  std::string header, first;
  std::getline(errors, header), std::getline(errors, first);  // time,solved,markers,rms_m,...
  std::vector<std::string> cells;
  for (std::istringstream row(first); std::getline(row, header, ',');) cells.push_back(header);
  ASSERT_GE(cells.size(), 4u) << first;
  EXPECT_NEAR(drawn_mm, 1e3 * std::stod(cells[3]), 0.2);
}
