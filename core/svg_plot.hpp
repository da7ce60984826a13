#pragma once
/// \file
/// A small, dependency-free SVG line/scatter plot for reports: series
/// (lines, scatter points, emphasised markers such as curve knots), axes,
/// ticks, labels, a legend and optional vertical lines (e.g. stage changes);
/// several plots can share one figure side by side (svg_figure). The output
/// is a standalone SVG document, or just the <svg> element to inline in HTML:
/// every plot clips to its own clipPath with an id derived from its content,
/// so many plots can live in one HTML page.
///
/// Example:
///   SvgPlot plot("Knee extensor", "angle [deg]", "torque [N·m]");
///   plot.add_line(angle, torque, "fit");
///   plot.add_points(angle_data, torque_data, "data");
///   write_file_atomic("fit.svg", plot.to_svg());

#include <string>
#include <vector>

namespace bodytwin {

struct SvgSeries {
  std::vector<double> x, y;
  std::string label;
  std::string color;    ///< CSS colour; empty = next from the palette
  bool points = false;  ///< scatter instead of a line
  bool dashed = false;
  bool markers = false;  ///< with points: larger opaque dots (e.g. curve knots)
};

class SvgPlot {
 public:
  SvgPlot(std::string title, std::string x_label, std::string y_label);

  SvgPlot& add_line(const std::vector<double>& x, const std::vector<double>& y, const std::string& label = "",
                    const std::string& color = "", bool dashed = false);
  SvgPlot& add_points(const std::vector<double>& x, const std::vector<double>& y, const std::string& label = "",
                      const std::string& color = "");
  /// Larger opaque dots (with a white rim), e.g. the knots of a curve.
  SvgPlot& add_markers(const std::vector<double>& x, const std::vector<double>& y, const std::string& label = "",
                       const std::string& color = "");
  /// A labelled vertical line at x (e.g. a stage boundary or an event).
  SvgPlot& add_vertical(double x, const std::string& label = "");
  /// Fixes an axis range instead of fitting the data.
  SvgPlot& x_range(double lo, double hi);
  SvgPlot& y_range(double lo, double hi);
  SvgPlot& size(int width_px, int height_px);

  /// The SVG document. Non-finite samples break a line (gaps stay visible).
  std::string to_svg() const;
  /// Just the <svg> element (no XML declaration), for inlining in HTML.
  std::string to_svg_element() const;

  const std::vector<SvgSeries>& series() const { return series_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  std::string clip_id() const;

  std::string title_, x_label_, y_label_;
  std::vector<SvgSeries> series_;
  std::vector<std::pair<double, std::string>> verticals_;
  bool fixed_x_ = false, fixed_y_ = false;
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
  int width_ = 640, height_ = 400;
};

/// Plots side by side under a common title, `columns` per row (0: all in one
/// row), each at its own size(); one <svg> element (no XML declaration), so it
/// can be written as a file or inlined in HTML.
std::string svg_figure(const std::string& title, const std::vector<SvgPlot>& panels, int columns = 0);

/// "Nice" tick positions covering [lo, hi] (about `target` ticks, steps of 1, 2 or 5 × 10^k).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// Width [px] that `text` takes in a sans-serif font of `font_px`, estimated
/// from character classes (narrow punctuation, digits, capitals) on the wide
/// side of common fonts (DejaVu Sans, Liberation Sans, Arial), so text laid
/// out with it is not cut off by the figure's edge.
double text_width_px(const std::string& text, double font_px);

/// `text` broken at spaces into lines no wider than `max_px` (a single word
/// wider than that stays on its own line).
std::vector<std::string> wrap_text(const std::string& text, double max_px, double font_px);

/// Escapes &, <, >, " for XML text and attributes.
std::string xml_escape(const std::string& s);

}  // namespace bodytwin
