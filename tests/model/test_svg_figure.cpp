// Figures of several plots (svg_figure), knot markers, and clip-path ids
// that stay distinct when many plots share one HTML page.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>

#include "core/svg_plot.hpp"
#include "model/muscle_plot.hpp"
#include "model/torque_muscle_data.hpp"

using namespace bodytwin;

namespace {

std::vector<std::string> all(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

}  // namespace

TEST(SvgFigure, PanelsSitSideBySideAndEachClipsToItsOwnArea) {
  SvgPlot a("a", "x", "y"), b("b", "x", "y"), c("c", "x", "y");
  a.size(300, 200).add_line({0, 1}, {0, 1});
  b.size(250, 240).add_line({0, 1}, {1, 0});
  c.size(300, 200).add_line({0, 1}, {0, 1});
  const std::string two_rows = svg_figure("Fig <1>", {a, b, c}, 2);
  EXPECT_EQ(two_rows.rfind("<svg", 0), 0u);
  EXPECT_NE(two_rows.find("Fig &lt;1&gt;"), std::string::npos);
  // Row 1: a at x 0, b at x 300; row 2 starts below the taller panel (b, 240 px).
  EXPECT_EQ(all(two_rows, "<g transform=\"translate\\(([0-9]+,[0-9]+)\\)\">"),
            (std::vector<std::string>{"0,30", "300,30", "0,270"}));
  EXPECT_NE(two_rows.find("width=\"550\" height=\"470\""), std::string::npos);
  // Different plots get different clip ids; every reference has its definition.
  const auto defs = all(two_rows, "<clipPath id=\"([^\"]+)\"");
  const auto refs = all(two_rows, "clip-path=\"url\\(#([^)]+)\\)\"");
  ASSERT_EQ(defs.size(), 3u);
  EXPECT_NE(defs[0], defs[1]);
  EXPECT_EQ(refs, defs);
  EXPECT_EQ(std::set<std::string>(defs.begin(), defs.end()).size(), 3u);  // a and c differ only in title
  // One row by default.
  EXPECT_EQ(all(svg_figure("t", {a, b}), "translate\\(([0-9]+,[0-9]+)\\)"),
            (std::vector<std::string>{"0,30", "300,30"}));
}

TEST(SvgFigure, MarkersAreLargerOpaqueDots) {
  SvgPlot p("t", "x", "y");
  p.size(170, 150).x_range(0, 10).y_range(0, 10);
  p.add_markers({0, 10}, {0, 10}, "knots", "#d62728").add_points({5}, {5});
  const std::string svg = p.to_svg_element();
  EXPECT_EQ(all(svg, "<circle [^>]*r=\"(3\\.5)\"").size(), 2u);
  EXPECT_EQ(all(svg, "<circle [^>]*r=\"(2)\"").size(), 1u);
  EXPECT_NE(svg.find("cx=\"70.00\" cy=\"100.00\" r=\"3.5\" stroke=\"white\" stroke-width=\"1\" fill=\"#d62728\""),
            std::string::npos)
      << svg;
}

TEST(MusclePlot, ThreeCurvePanelsWithTheirKnotsOnTheSharedWriter) {
  const TorqueMuscle m(muscle_from_data_set("anderson2007", "knee_extension", 80, 1.8));
  const std::vector<SvgPlot> panels = muscle_curve_plots(m);
  ASSERT_EQ(panels.size(), 3u);
  // Panel 1: tA over its domain with one marker per knot; the curve peaks at 1.
  const SvgSeries& ta = panels[0].series()[0];
  EXPECT_NEAR(*std::max_element(ta.y.begin(), ta.y.end()), 1.0, 1e-3);
  ASSERT_EQ(panels[0].series().size(), 2u);
  EXPECT_TRUE(panels[0].series()[1].markers);
  EXPECT_EQ(panels[0].series()[1].x.size(), m.active_curve().knots().size());
  // Panel 2: sample 100 of 200 on [-1.2, 1.2] is the isometric point, tV(0) = 1.
  const SvgSeries& tv = panels[1].series()[0];
  ASSERT_EQ(tv.x.size(), 201u);
  EXPECT_EQ(tv.x[100], 0.0);
  EXPECT_NEAR(tv.y[100], 1.0, 1e-9);
  // Anderson's knee extensor has no passive curve: a flat line, no knots.
  ASSERT_TRUE(m.passive_curve().empty());
  EXPECT_EQ(panels[2].series().size(), 1u);
  const std::string svg = muscle_curves_svg(m);
  EXPECT_NE(svg.find("passive tP (none)"), std::string::npos);
  EXPECT_EQ(all(svg, "(<svg )").size(), 4u);  // the figure and its three panels
  EXPECT_NE(svg.find("knee_extension"), std::string::npos);
  EXPECT_NE(svg.find("active torque-angle tA"), std::string::npos);
}

TEST(MusclePlot, JointTorquePlotShowsEachMuscleActiveAndPassive) {
  const TorqueMuscle ext(muscle_from_data_set("anderson2007", "knee_extension", 80, 1.8));
  const TorqueMuscle flex(muscle_from_data_set("anderson2007", "knee_flexion", 80, 1.8));
  const SvgPlot p = joint_torque_plot("knee", {&ext, &flex}, 0.0, 2.0);
  ASSERT_EQ(p.series().size(), 4u);
  // Series 0: the extensor at a = 1 equals the muscle's own joint torque.
  const SvgSeries& s = p.series()[0];
  EXPECT_NEAR(s.y[50], ext.evaluate(s.x[50] * M_PI / 180.0, 0, 1).joint_torque, 1e-9);
  EXPECT_TRUE(p.series()[1].dashed);
  EXPECT_NEAR(p.series()[3].y[10], flex.evaluate(p.series()[3].x[10] * M_PI / 180.0, 0, 0).joint_torque, 1e-9);
}
