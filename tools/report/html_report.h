// Results a person can look at: one self-contained HTML page (inline CSS, thumbnails as PNG data:
// URIs, no script, no external reference) with, for each query, its thumbnail and its hits (rank,
// name, distance, class and whether it is the query's), and for kinds with a flow the matched
// regions of the query and the hit in the same colours.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace topomatch {

// A query or a hit as the page shows it.
struct ReportModel {
  std::string name;                    // a file name or an index label
  std::string label;                   // its class; empty when unknown
  std::vector<uint8_t> thumbnail_png;  // empty: a "no picture" box (the mesh could not be loaded)
};

struct ReportHit {
  uint32_t rank = 0;  // 1 for the nearest
  ReportModel model;
  double distance = 0;
  // For kinds with a flow: the query and this hit drawn with matched regions in the same colour
  // (render_region_thumbnail with RegionPairing's shared ids); both empty otherwise.
  std::vector<uint8_t> query_regions_png;
  std::vector<uint8_t> hit_regions_png;
};

struct ReportRow {
  ReportModel query;
  std::vector<ReportHit> hits;
};

struct Report {
  std::string title = "topomatch results";
  std::vector<std::string> notes;  // one paragraph each under the title (the command, the kind, ...)
  std::vector<ReportRow> rows;
};

struct HtmlReportOptions {
  uint32_t thumbnail_pixels = 160;  // shown size of a thumbnail (CSS pixels); the region pair is half each
  int distance_digits = 4;          // significant digits of the distances, 1 to 17
};

// Text with & < > " ' replaced by their character references, safe in content and in attributes.
std::string html_escape(const std::string& text);

// The page. A hit's border is green when its class is the query's, red when both are known and
// differ, grey when either is unknown (the caption says the same in words, for colour-blind
// readers). Throws Error(kInvalidArgument) for options out of range.
std::string html_report(const Report& report, const HtmlReportOptions& options = {});

// The page written to a temporary file and renamed over path (core/file_io.h); throws Error(kIo).
void write_html_report(const std::string& path, const Report& report, const HtmlReportOptions& options = {});

}  // namespace topomatch
