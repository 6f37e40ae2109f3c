// Precision-recall curves written out for people: CSV for spreadsheets and a self-contained SVG
// plot (no external fonts, scripts or stylesheets) comparing several methods in one figure.
#pragma once

#include <string>
#include <vector>

namespace topomatch {

// One method's precision-recall points, recall ascending (the PSB sampling: 0.05, 0.10, ..., 1.0).
struct NamedCurve {
  std::string name;
  std::vector<double> recall;
  std::vector<double> precision;
};

// "method,recall,precision" then one row per point; names quoted per RFC 4180 when needed and
// numbers in the shortest form that reads back to the same double.
// Throws kInvalidArgument when a curve's recall and precision differ in length.
std::string precision_recall_csv(const std::vector<NamedCurve>& curves);

// An SVG plot of all curves (axes 0..1 with ticks every 0.1, grid, axis labels, title, a legend
// beside the plot so it never hides a curve). Colours cycle through the Okabe-Ito colour-blind-safe
// palette, and dash patterns change once the palette is exhausted. Non-finite points are left out;
// values outside 0..1 are drawn clamped to the frame.
// Throws kInvalidArgument when a curve's recall and precision differ in length.
std::string precision_recall_svg(const std::vector<NamedCurve>& curves, const std::string& title);

}  // namespace topomatch
