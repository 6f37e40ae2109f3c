#include "eval/plot_svg.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace topomatch {

namespace {

void check_curves(const std::vector<NamedCurve>& curves) {
  for (const NamedCurve& c : curves) {
    if (c.recall.size() != c.precision.size()) {
      fail(ErrorCode::kInvalidArgument, "precision-recall curve '" + c.name + "' has " +
                                            std::to_string(c.recall.size()) + " recall values but " +
                                            std::to_string(c.precision.size()) + " precision values");
    }
  }
}

// Shortest text that parses back to the same double (to_chars is locale-independent, unlike printf).
std::string shortest(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab/newline are not allowed in XML 1.0 at all.
        if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\n') {
          out += ' ';
        } else {
          out += ch;
        }
    }
  }
  return out;
}

// Fixed-point with 'digits' decimals, locale-independent.
std::string fixed(double v, int digits) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits);
  return std::string(buf, res.ptr);
}

// Okabe & Ito (2008) palette without its yellow, which is unreadable on white.
constexpr const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};
constexpr size_t kPaletteSize = sizeof kPalette / sizeof kPalette[0];
constexpr const char* kDashes[] = {"", "8 4", "2 3", "8 3 2 3"};
constexpr size_t kDashCount = sizeof kDashes / sizeof kDashes[0];

// Layout (SVG user units): the plot square on the left, the legend column on the right.
constexpr double kLeft = 70, kTop = 50, kSide = 400, kLegendX = kLeft + kSide + 30;
constexpr double kHeight = kTop + kSide + 60;

double to_x(double recall) {
  return kLeft + kSide * std::clamp(recall, 0.0, 1.0);
}
double to_y(double precision) {
  return kTop + kSide * (1.0 - std::clamp(precision, 0.0, 1.0));
}

}  // namespace

std::string precision_recall_csv(const std::vector<NamedCurve>& curves) {
  check_curves(curves);
  std::string out = "method,recall,precision\n";
  for (const NamedCurve& c : curves) {
    const std::string name = csv_field(c.name);
    for (size_t i = 0; i < c.recall.size(); ++i) {
      out += name + "," + shortest(c.recall[i]) + "," + shortest(c.precision[i]) + "\n";
    }
  }
  return out;
}

std::string precision_recall_svg(const std::vector<NamedCurve>& curves, const std::string& title) {
  check_curves(curves);
  const double legend_h = 24.0 * static_cast<double>(curves.size()) + 16;
  const double height = std::max(kHeight, kTop + legend_h + 10);
  // Legend as wide as the longest name (about 0.6 em per character of sans-serif at 13 units).
  size_t longest = 0;
  for (const NamedCurve& c : curves) longest = std::max(longest, c.name.size());
  const double legend_w = std::max(120.0, 50.0 + 7.8 * static_cast<double>(std::min<size_t>(longest, 200)));
  const double width = kLegendX + legend_w + 10;
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fixed(width, 0) + "\" height=\"" + fixed(height, 0) +
       "\" viewBox=\"0 0 " + fixed(width, 0) + " " + fixed(height, 0) +
       "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  s += "<title>" + xml_escape(title) + "</title>\n";
  s += "<rect x=\"0\" y=\"0\" width=\"" + fixed(width, 0) + "\" height=\"" + fixed(height, 0) + "\" fill=\"white\"/>\n";
  s += "<text x=\"" + fixed(kLeft + kSide / 2, 1) +
       "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\" "
       "font-weight=\"bold\">" +
       xml_escape(title) + "</text>\n";

  // Grid and ticks every 0.1 on both axes.
  s += "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (int i = 1; i < 10; ++i) {
    const double t = i / 10.0;
    s += "<line x1=\"" + fixed(to_x(t), 1) + "\" y1=\"" + fixed(kTop, 1) + "\" x2=\"" + fixed(to_x(t), 1) + "\" y2=\"" +
         fixed(kTop + kSide, 1) + "\"/>\n";
    s += "<line x1=\"" + fixed(kLeft, 1) + "\" y1=\"" + fixed(to_y(t), 1) + "\" x2=\"" + fixed(kLeft + kSide, 1) +
         "\" y2=\"" + fixed(to_y(t), 1) + "\"/>\n";
  }
  s += "</g>\n";
  s += "<rect x=\"" + fixed(kLeft, 1) + "\" y=\"" + fixed(kTop, 1) + "\" width=\"" + fixed(kSide, 1) + "\" height=\"" +
       fixed(kSide, 1) + "\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
  s += "<g stroke=\"black\" stroke-width=\"1\">\n";
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    s += "<line x1=\"" + fixed(to_x(t), 1) + "\" y1=\"" + fixed(kTop + kSide, 1) + "\" x2=\"" + fixed(to_x(t), 1) +
         "\" y2=\"" + fixed(kTop + kSide + 6, 1) + "\"/>\n";
    s += "<line x1=\"" + fixed(kLeft - 6, 1) + "\" y1=\"" + fixed(to_y(t), 1) + "\" x2=\"" + fixed(kLeft, 1) +
         "\" y2=\"" + fixed(to_y(t), 1) + "\"/>\n";
  }
  s += "</g>\n";
  s += "<g fill=\"black\">\n";
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    s += "<text x=\"" + fixed(to_x(t), 1) + "\" y=\"" + fixed(kTop + kSide + 21, 1) + "\" text-anchor=\"middle\">" +
         fixed(t, 1) + "</text>\n";
    s += "<text x=\"" + fixed(kLeft - 10, 1) + "\" y=\"" + fixed(to_y(t) + 4.5, 1) + "\" text-anchor=\"end\">" +
         fixed(t, 1) + "</text>\n";
  }
  s += "<text x=\"" + fixed(kLeft + kSide / 2, 1) + "\" y=\"" + fixed(kTop + kSide + 45, 1) +
       "\" text-anchor=\"middle\" font-size=\"14\">Recall</text>\n";
  s += "<text x=\"18\" y=\"" + fixed(kTop + kSide / 2, 1) +
       "\" text-anchor=\"middle\" font-size=\"14\" "
       "transform=\"rotate(-90 18 " +
       fixed(kTop + kSide / 2, 1) + ")\">Precision</text>\n";
  s += "</g>\n";

  // Curves: polyline through the finite points with a small marker on each.
  for (size_t k = 0; k < curves.size(); ++k) {
    const NamedCurve& c = curves[k];
    const std::string colour = kPalette[k % kPaletteSize];
    const std::string dash = kDashes[(k / kPaletteSize) % kDashCount];
    std::string points;
    std::string markers;
    for (size_t i = 0; i < c.recall.size(); ++i) {
      if (!std::isfinite(c.recall[i]) || !std::isfinite(c.precision[i])) continue;
      const std::string x = fixed(to_x(c.recall[i]), 2), y = fixed(to_y(c.precision[i]), 2);
      if (!points.empty()) points += ' ';
      points += x + "," + y;
      markers += "<circle cx=\"" + x + "\" cy=\"" + y + "\" r=\"2.5\"/>";
    }
    s += "<g fill=\"" + colour + "\" stroke=\"" + colour + "\"><title>" + xml_escape(c.name) + "</title>\n";
    s += "<polyline fill=\"none\" stroke-width=\"2\" stroke-linejoin=\"round\"";
    if (!dash.empty()) s += " stroke-dasharray=\"" + dash + "\"";
    s += " points=\"" + points + "\"/>\n";
    s += markers + "\n</g>\n";
  }

  // Legend beside the plot.
  s += "<g>\n<rect x=\"" + fixed(kLegendX - 8, 1) + "\" y=\"" + fixed(kTop, 1) + "\" width=\"" + fixed(legend_w, 1) +
       "\" height=\"" + fixed(legend_h, 1) + "\" fill=\"white\" stroke=\"#888888\"/>\n";
  for (size_t k = 0; k < curves.size(); ++k) {
    const std::string colour = kPalette[k % kPaletteSize];
    const std::string dash = kDashes[(k / kPaletteSize) % kDashCount];
    const double y = kTop + 20 + 24.0 * static_cast<double>(k);
    s += "<line x1=\"" + fixed(kLegendX, 1) + "\" y1=\"" + fixed(y, 1) + "\" x2=\"" + fixed(kLegendX + 30, 1) +
         "\" y2=\"" + fixed(y, 1) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"";
    if (!dash.empty()) s += " stroke-dasharray=\"" + dash + "\"";
    s += "/>\n<circle cx=\"" + fixed(kLegendX + 15, 1) + "\" cy=\"" + fixed(y, 1) + "\" r=\"2.5\" fill=\"" + colour +
         "\"/>\n";
    s += "<text x=\"" + fixed(kLegendX + 38, 1) + "\" y=\"" + fixed(y + 4.5, 1) + "\">" + xml_escape(curves[k].name) +
         "</text>\n";
  }
  s += "</g>\n</svg>\n";
  return s;
}

}  // namespace topomatch
