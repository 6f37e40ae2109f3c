#include "report/html_report.h"

#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/file_io.h"
#include "report/png_writer.h"

namespace topomatch {
namespace {

std::string px(uint32_t n) {
  return std::to_string(n) + "px";
}

std::string image(const std::vector<uint8_t>& png, const std::string& alt, uint32_t size, const char* cls) {
  const std::string wh = " width=\"" + std::to_string(size) + "\" height=\"" + std::to_string(size) + "\"";
  if (png.empty()) return std::string("<div class=\"missing ") + cls + "\">no picture</div>";
  return std::string("<img class=\"") + cls + "\"" + wh + " alt=\"" + html_escape(alt) + "\" src=\"" +
         png_data_uri(png) + "\">";
}

std::string class_line(const std::string& label) {
  return label.empty() ? std::string("class unknown") : "class " + html_escape(label);
}

void append_hit(std::string& out, const ReportRow& row, const ReportHit& hit, const HtmlReportOptions& o) {
  const bool known = !row.query.label.empty() && !hit.model.label.empty();
  const bool same = known && row.query.label == hit.model.label;
  const char* cls = !known ? "hit" : same ? "hit same" : "hit other";
  char distance[64];
  std::snprintf(distance, sizeof distance, "%.*g", o.distance_digits, hit.distance);
  out += std::string("<figure class=\"") + cls + "\">";
  out += image(hit.model.thumbnail_png, hit.model.name, o.thumbnail_pixels, "thumb");
  out += "<figcaption><span class=\"rank\">#" + std::to_string(hit.rank) + "</span> " + html_escape(hit.model.name) +
         "<br>distance " + distance + "<br>" + class_line(hit.model.label);
  if (known)
    out += same ? " <span class=\"yes\">&#10003; same class</span>" : " <span class=\"no\">&#10007; other class</span>";
  out += "</figcaption>";
  if (!hit.query_regions_png.empty() || !hit.hit_regions_png.empty()) {
    const uint32_t half = o.thumbnail_pixels / 2;
    out += "<div class=\"pair\" title=\"matched regions: same colour on the query (left) and the hit (right)\">";
    out += image(hit.query_regions_png, "query, matched regions", half, "half");
    out += image(hit.hit_regions_png, hit.model.name + ", matched regions", half, "half");
    out += "</div><div class=\"small\">matched regions: query | hit</div>";
  }
  out += "</figure>\n";
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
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
        out += "&#39;";
        break;
      default:
        out += c;
        break;
    }
  }
  return out;
}

std::string html_report(const Report& report, const HtmlReportOptions& options) {
  const HtmlReportOptions& o = options;
  if (o.thumbnail_pixels < 16 || o.thumbnail_pixels > 2048)
    fail(ErrorCode::kInvalidArgument, "html_report: thumbnail_pixels must be in [16, 2048]");
  if (o.distance_digits < 1 || o.distance_digits > 17)
    fail(ErrorCode::kInvalidArgument, "html_report: distance_digits must be in [1, 17]");
  const std::string t = px(o.thumbnail_pixels), h = px(o.thumbnail_pixels / 2);
  std::string out;
  // The page's greys are neutral, so nothing but a thumbnail has the mesh's bluish shade (the
  // browser test, tests/report/html_screenshot.sh, finds the thumbnails by it).
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(report.title) +
         "</title>\n<style>\n"
         "body{font:14px/1.35 sans-serif;margin:16px;background:#eeeeee;color:#1f1f1f}\n"
         "h1{font-size:20px;margin:0 0 6px}\n"
         "p.note{margin:2px 0;color:#505050}\n"
         "section.row{display:flex;flex-wrap:wrap;gap:10px;align-items:flex-start;margin:12px 0;padding:10px;"
         "background:#fafafa;border-radius:6px}\n"
         "figure{margin:0;padding:5px;border:3px solid #bbbbbb;border-radius:6px;background:#fff;width:" +
         t +
         "}\n"
         "figure.query{border-color:#2b4c7e}\n"
         "figure.same{border-color:#2e9d4a}\n"
         "figure.other{border-color:#d0342c}\n"
         "img.thumb,div.missing.thumb{display:block;width:" +
         t + ";height:" + t +
         "}\n"
         "div.pair{display:flex;margin-top:4px}\n"
         "img.half,div.missing.half{display:block;width:" +
         h + ";height:" + h +
         "}\n"
         "div.missing{box-sizing:border-box;border:1px dashed #999999;color:#666666;font-size:12px;display:flex;"
         "align-items:center;justify-content:center}\n"
         "figcaption{font-size:12px;margin-top:4px;overflow-wrap:anywhere}\n"
         ".rank{font-weight:bold}\n.small{font-size:11px;color:#666666}\n"
         ".yes{color:#2e9d4a}\n.no{color:#d0342c}\n"
         "</style>\n</head>\n<body>\n<h1>" +
         html_escape(report.title) + "</h1>\n";
  for (const std::string& note : report.notes) out += "<p class=\"note\">" + html_escape(note) + "</p>\n";
  out += "<p class=\"note\">" + std::to_string(report.rows.size()) + (report.rows.size() == 1 ? " query" : " queries") +
         ". A hit's border is green when its class is the query's, red when it is another, grey when either is "
         "unknown.</p>\n";
  for (const ReportRow& row : report.rows) {
    out += "<section class=\"row\">\n<figure class=\"query\">";
    out += image(row.query.thumbnail_png, row.query.name, o.thumbnail_pixels, "thumb");
    out += "<figcaption><b>query</b> " + html_escape(row.query.name) + "<br>" + class_line(row.query.label) +
           "</figcaption></figure>\n";
    for (const ReportHit& hit : row.hits) append_hit(out, row, hit, o);
    out += "</section>\n";
  }
  out += "</body>\n</html>\n";
  return out;
}

void write_html_report(const std::string& path, const Report& report, const HtmlReportOptions& options) {
  const std::string page = html_report(report, options);
  write_file_atomically(path, page.data(), page.size());
}

}  // namespace topomatch
