#include "core/svg_plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "core/format.hpp"

namespace bodytwin {

namespace {
const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

using Legend = std::vector<std::pair<std::string, std::string>>;  // label, colour

std::string fmt(double v) { return format_significant(v, 4); }  // tick labels
std::string px(double v) { return format_fixed(v, 2); }         // drawing coordinates

// The legend in the plot's top-right corner, as wide as its longest label
// (labels wider than the plot wrap), so no label runs past the edge.
std::string legend_svg(const Legend& legend, double L, double T, double W) {
  const double swatch = 17, max_text = std::max(40.0, W - swatch - 12);
  std::vector<std::vector<std::string>> lines;
  double widest = 0;
  for (const auto& entry : legend) {
    lines.push_back(wrap_text(entry.first, max_text, 12));
    for (const auto& l : lines.back()) widest = std::max(widest, text_width_px(l, 12));
  }
  const double x = std::max(L + 4, L + W - 8 - swatch - widest);
  std::ostringstream o;
  double y = T + 14;
  for (std::size_t i = 0; i < legend.size(); ++i) {
    o << "<rect x=\"" << px(x) << "\" y=\"" << px(y - 9) << "\" width=\"12\" height=\"10\" fill=\"" << legend[i].second
      << "\"/>\n";
    for (const auto& l : lines[i]) {
      o << "<text x=\"" << px(x + swatch) << "\" y=\"" << px(y) << "\">" << xml_escape(l) << "</text>\n";
      y += 16;
    }
  }
  return o.str();
}
}  // namespace

std::string xml_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

double text_width_px(const std::string& text, double font_px) {
  double em = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c & 0xC0) == 0x80) continue;  // UTF-8 continuation byte: counted with its lead byte
    if (c >= 0x80)
      em += 0.65;  // a non-ASCII character (°, ², ·, Greek): about a capital's width
    else if (std::string_view(" .,:;'!|()[]ijlft").find(static_cast<char>(c)) != std::string_view::npos)
      em += 0.35;
    else if (c == 'm' || c == 'w' || c == 'M' || c == 'W' || c == '%')
      em += 0.95;
    else if (std::isupper(c))
      em += 0.72;
    else
      em += 0.62;
  }
  return em * font_px;
}

std::vector<std::string> wrap_text(const std::string& text, double max_px, double font_px) {
  std::vector<std::string> lines;
  std::string line, word;
  std::istringstream words(text);
  while (words >> word) {
    const std::string longer = line.empty() ? word : line + " " + word;
    if (!line.empty() && text_width_px(longer, font_px) > max_px) {
      lines.push_back(line);
      line = word;
    } else {
      line = longer;
    }
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

SvgPlot::SvgPlot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

SvgPlot& SvgPlot::add_line(const std::vector<double>& x, const std::vector<double>& y, const std::string& label,
                           const std::string& color, bool dashed) {
  series_.push_back(SvgSeries{x, y, label, color, false, dashed});
  return *this;
}
SvgPlot& SvgPlot::add_points(const std::vector<double>& x, const std::vector<double>& y, const std::string& label,
                             const std::string& color) {
  series_.push_back(SvgSeries{x, y, label, color, true, false});
  return *this;
}
SvgPlot& SvgPlot::add_markers(const std::vector<double>& x, const std::vector<double>& y, const std::string& label,
                              const std::string& color) {
  series_.push_back(SvgSeries{x, y, label, color, true, false, true});
  return *this;
}
SvgPlot& SvgPlot::add_vertical(double x, const std::string& label) {
  verticals_.emplace_back(x, label);
  return *this;
}
SvgPlot& SvgPlot::x_range(double lo, double hi) {
  fixed_x_ = true, x_lo_ = lo, x_hi_ = hi;
  return *this;
}
SvgPlot& SvgPlot::y_range(double lo, double hi) {
  fixed_y_ = true, y_lo_ = lo, y_hi_ = hi;
  return *this;
}
SvgPlot& SvgPlot::size(int w, int h) {
  width_ = w, height_ = h;
  return *this;
}

// FNV-1a (64 bit) over everything drawn: equal ids mean equal plots, whose
// clip rectangles are equal too, so a page may hold any mix of plots.
std::string SvgPlot::clip_id() const {
  std::uint64_t h = 14695981039346656037ull;
  auto add = [&h](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  };
  auto text = [&](const std::string& s) { add(s.data(), s.size()), add("\0", 1); };
  auto nums = [&](const std::vector<double>& v) { add(v.data(), v.size() * sizeof(double)), add("\0", 1); };
  text(title_), text(x_label_), text(y_label_);
  for (const auto& s : series_) nums(s.x), nums(s.y), text(s.label), text(s.color);
  for (const auto& v : verticals_) add(&v.first, sizeof v.first), text(v.second);
  const double box[] = {x_lo_,           x_hi_, y_lo_, y_hi_, double(width_), double(height_), double(fixed_x_),
                        double(fixed_y_)};
  add(box, sizeof box);
  char buf[24];
  std::snprintf(buf, sizeof buf, "clip%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string SvgPlot::to_svg() const { return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + to_svg_element(); }

std::string SvgPlot::to_svg_element() const {
  double xl = x_lo_, xh = x_hi_, yl = y_lo_, yh = y_hi_;
  if (!fixed_x_ || !fixed_y_) {
    double ax = INFINITY, bx = -INFINITY, ay = INFINITY, by = -INFINITY;
    for (const auto& s : series_)
      for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        ax = std::min(ax, s.x[i]), bx = std::max(bx, s.x[i]);
        ay = std::min(ay, s.y[i]), by = std::max(by, s.y[i]);
      }
    for (const auto& v : verticals_) ax = std::min(ax, v.first), bx = std::max(bx, v.first);
    if (!(bx >= ax)) ax = 0, bx = 1;
    if (!(by >= ay)) ay = 0, by = 1;
    if (bx == ax) ax -= 0.5, bx += 0.5;
    if (by == ay) ay -= 0.5, by += 0.5;
    const double py = 0.05 * (by - ay);
    if (!fixed_x_) xl = ax, xh = bx;
    if (!fixed_y_) yl = ay - py, yh = by + py;
  }
  // A title wider than the plot wraps onto more lines, which push the axes down.
  const std::vector<std::string> title = wrap_text(title_, width_ - 16, 14);
  const double L = 70, R = 20, T = 36 + 17 * static_cast<double>(title.size() - 1), B = 50;
  const double W = width_ - L - R, H = height_ - T - B;
  auto sx = [&](double x) { return L + (x - xl) / (xh - xl) * W; };
  auto sy = [&](double y) { return T + (yh - y) / (yh - yl) * H; };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height_
    << "\" viewBox=\"0 0 " << width_ << " " << height_ << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (std::size_t i = 0; i < title.size(); ++i)
    o << "<text x=\"" << px(width_ / 2.0) << "\" y=\"" << 20 + 17 * i
      << "\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">" << xml_escape(title[i]) << "</text>\n";
  for (double t : nice_ticks(xl, xh)) {
    o << "<line x1=\"" << px(sx(t)) << "\" y1=\"" << px(T) << "\" x2=\"" << px(sx(t)) << "\" y2=\"" << px(T + H)
      << "\" stroke=\"#eee\"/>\n";
    o << "<text x=\"" << px(sx(t)) << "\" y=\"" << px(T + H + 16) << "\" text-anchor=\"middle\">" << fmt(t)
      << "</text>\n";
  }
  for (double t : nice_ticks(yl, yh)) {
    o << "<line x1=\"" << px(L) << "\" y1=\"" << px(sy(t)) << "\" x2=\"" << px(L + W) << "\" y2=\"" << px(sy(t))
      << "\" stroke=\"#eee\"/>\n";
    o << "<text x=\"" << px(L - 6) << "\" y=\"" << px(sy(t) + 4) << "\" text-anchor=\"end\">" << fmt(t) << "</text>\n";
  }
  o << "<rect x=\"" << px(L) << "\" y=\"" << px(T) << "\" width=\"" << px(W) << "\" height=\"" << px(H)
    << "\" fill=\"none\" stroke=\"#333\"/>\n";
  o << "<text x=\"" << px(L + W / 2) << "\" y=\"" << px(height_ - 10) << "\" text-anchor=\"middle\">"
    << xml_escape(x_label_) << "</text>\n";
  o << "<text transform=\"translate(16," << px(T + H / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
    << xml_escape(y_label_) << "</text>\n";
  const std::string clip = clip_id();
  o << "<clipPath id=\"" << clip << "\"><rect x=\"" << px(L) << "\" y=\"" << px(T) << "\" width=\"" << px(W)
    << "\" height=\"" << px(H) << "\"/></clipPath>\n<g clip-path=\"url(#" << clip << ")\">\n";
  for (const auto& v : verticals_) {
    o << "<line x1=\"" << px(sx(v.first)) << "\" y1=\"" << px(T) << "\" x2=\"" << px(sx(v.first)) << "\" y2=\""
      << px(T + H) << "\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>\n";
    if (!v.second.empty())
      o << "<text x=\"" << px(sx(v.first) + 3) << "\" y=\"" << px(T + 12) << "\" fill=\"#555\">" << xml_escape(v.second)
        << "</text>\n";
  }
  int k = 0;
  Legend legend;
  for (const auto& s : series_) {
    const std::string color = s.color.empty() ? kPalette[k++ % 8] : s.color;
    const size_t n = std::min(s.x.size(), s.y.size());
    if (s.points) {
      const char* style = s.markers ? "\" r=\"3.5\" stroke=\"white\" stroke-width=\"1\" fill=\""
                                    : "\" r=\"2\" fill-opacity=\"0.6\" fill=\"";
      for (size_t i = 0; i < n; ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          o << "<circle cx=\"" << px(sx(s.x[i])) << "\" cy=\"" << px(sy(s.y[i])) << style << color << "\"/>\n";
    } else {
      std::string d;
      bool pen = false;
      for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
          pen = false;
          continue;
        }
        d += (pen ? "L" : "M") + px(sx(s.x[i])) + " " + px(sy(s.y[i])) + " ";
        pen = true;
      }
      o << "<path d=\"" << d << "\" fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.5\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
    }
    if (!s.label.empty()) legend.emplace_back(s.label, color);
  }
  o << "</g>\n";
  o << legend_svg(legend, L, T, W);
  o << "</svg>\n";
  return o.str();
}

std::string svg_figure(const std::string& title, const std::vector<SvgPlot>& panels, int columns) {
  const std::size_t per_row = columns > 0 ? static_cast<std::size_t>(columns) : std::max<std::size_t>(1, panels.size());
  int panels_width = 200;
  for (std::size_t i = 0; i < panels.size(); i += per_row) {
    int row = 0;
    for (std::size_t k = i; k < std::min(panels.size(), i + per_row); ++k) row += panels[k].width();
    panels_width = std::max(panels_width, row);
  }
  const std::vector<std::string> lines = wrap_text(title, panels_width - 16, 15);
  const int top = 30 + 18 * static_cast<int>(lines.size() - 1);
  // Panel positions: rows as tall as their tallest panel.
  std::vector<std::pair<int, int>> at;
  int width = 0, y = top, row_h = 0, x = 0;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    if (i % per_row == 0 && i > 0) y += row_h, x = 0, row_h = 0;
    at.emplace_back(x, y);
    x += panels[i].width();
    width = std::max(width, x);
    row_h = std::max(row_h, panels[i].height());
  }
  const int height = y + row_h;
  width = std::max(width, 200);
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 "
    << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (std::size_t i = 0; i < lines.size(); ++i)
    o << "<text x=\"" << width / 2 << "\" y=\"" << 20 + 18 * i
      << "\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">" << xml_escape(lines[i]) << "</text>\n";
  for (std::size_t i = 0; i < panels.size(); ++i)
    o << "<g transform=\"translate(" << at[i].first << "," << at[i].second << ")\">\n"
      << panels[i].to_svg_element() << "</g>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace bodytwin
