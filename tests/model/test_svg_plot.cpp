// The SVG plotting module: valid structure, scaling, gaps and escaping.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "core/svg_plot.hpp"

using namespace bodytwin;

TEST(SvgPlot, TicksAreNiceAndCoverTheRange) {
  EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const auto t = nice_ticks(-0.37, 1.21, 6);
  ASSERT_FALSE(t.empty());
  EXPECT_GE(t.front(), -0.37);
  EXPECT_LE(t.back(), 1.21);
  EXPECT_NEAR(t[1] - t[0], 0.5, 1e-12);  // range 1.58 / 6 = 0.26 -> step 0.5
  EXPECT_TRUE(nice_ticks(1, 1).empty());
}

TEST(SvgPlot, DrawsSeriesWithGapsLegendAndMarkers) {
  SvgPlot p("Torque <knee> & hip", "angle [deg]", "torque [N·m]");
  p.add_line({0, 1, 2, 3, 4}, {0, 1, NAN, 3, 4}, "fit");
  p.add_points({0, 2, 4}, {0.5, 2.5, 3.5}, "data");
  p.add_vertical(2.0, "heel strike");
  const std::string svg = p.to_svg();
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("Torque &lt;knee&gt; &amp; hip"), std::string::npos);
  // The NaN splits the line into two sub-paths (two "M" commands).
  std::smatch mm;
  ASSERT_TRUE(std::regex_search(svg, mm, std::regex("<path d=\"([^\"]*)\"")));
  const std::string d = mm[1];
  EXPECT_EQ(std::count(d.begin(), d.end(), 'M'), 2);
  EXPECT_EQ(std::count(d.begin(), d.end(), 'L'), 2);
  size_t circles = 0;
  for (size_t pos = svg.find("<circle"); pos != std::string::npos; pos = svg.find("<circle", pos + 1)) ++circles;
  EXPECT_EQ(circles, 3u);
  EXPECT_NE(svg.find("heel strike"), std::string::npos);
  EXPECT_NE(svg.find(">fit<"), std::string::npos);
  EXPECT_NE(svg.find(">data<"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(SvgPlot, FixedRangesMapDataLinearly) {
  SvgPlot p("t", "x", "y");
  p.size(170, 150).x_range(0, 10).y_range(0, 10);  // plot area: x 70..150, y 36..100
  p.add_points({0, 10}, {0, 10});
  const std::string svg = p.to_svg_element();
  EXPECT_NE(svg.find("cx=\"70.00\" cy=\"100.00\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("cx=\"150.00\" cy=\"36.00\""), std::string::npos) << svg;
}

// Long legend labels and titles stay inside the plot: the legend moves left
// by its longest label, a label wider than the plot wraps, and a long title
// wraps onto lines that each fit. Widths use the module's own estimate; the
// report's browser test measures the real layout.
TEST(SvgPlot, LongLegendLabelsAndTitlesStayInside) {
  const std::string label = "ankle_flexion_r.extensor (passive, at the identified slack angle)";
  const std::string title = "Interaction: lumbar moment of the person against the exoskeleton's moment over the lift";
  SvgPlot plot(title, "time [s]", "moment [N·m]");
  plot.add_line({0, 1}, {0, 1}, label).add_line({0, 1}, {1, 0}, "short").size(360, 300);
  const std::string svg = plot.to_svg();
  const std::regex text("<text x=\"([0-9.]+)\" y=\"[0-9.]+\"( text-anchor=\"middle\")?[^>]*>([^<]*)</text>");
  int title_lines = 0;
  bool saw_label_start = false;
  for (std::sregex_iterator it(svg.begin(), svg.end(), text), end; it != end; ++it) {
    const double x = std::stod((*it)[1]);
    const bool middle = (*it)[2].matched;
    const std::string s = (*it)[3];
    const double w = text_width_px(s, s.empty() || title.find(s) == std::string::npos ? 12 : 14);
    const double left = middle ? x - w / 2 : x, right = middle ? x + w / 2 : x + w;
    EXPECT_GE(left, 0) << s;
    EXPECT_LE(right, 360) << s;
    if (title.find(s) != std::string::npos && !s.empty()) ++title_lines;
    if (label.rfind(s, 0) == 0 && !s.empty()) saw_label_start = true;
  }
  EXPECT_GE(title_lines, 2);
  EXPECT_TRUE(saw_label_start);
  EXPECT_EQ(wrap_text("a b c", 1000, 12), (std::vector<std::string>{"a b c"}));
  EXPECT_EQ(wrap_text("", 10, 12), (std::vector<std::string>{""}));
  EXPECT_GT(text_width_px("WWW", 12), text_width_px("iii", 12));
}
