// cli/error_report_output.cpp — the files of `tileshade error-report`: JSON and CSV of every point, SVG Pareto charts, the HTML page, FLIP map PNGs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/error_report.h"
#include "cli/flip_png.h"
#include "cli/png_image.h"
#include "scene/atomic_file.h"

namespace tileshade::cli {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string escapeXml(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json pointJson(const ReportPoint& p) {
  nlohmann::json j;
  j["setting"] = p.setting.name;
  j["what"] = p.setting.what;
  j["shipping"] = p.setting.shipping;
  j["frame_ms"] = p.frame_ms;
  j["median_ms"] = p.median_ms;
  j["q1_ms"] = p.q1_ms;
  j["q3_ms"] = p.q3_ms;
  j["min_ms"] = p.min_ms;
  j["max_ms"] = p.max_ms;
  j["workers"] = p.workers;
  j["lit_light_pixels"] = p.lit_light_pixels;
  j["ns_per_lit_light_pixel_per_core"] = p.ns_per_lit_px_core;
  j["repetitions"] = p.frame_ms.size();
  j["vs_shipping_ms"] = {{"median", p.vs_shipping_ms}, {"q1", p.vs_shipping_q1}, {"q3", p.vs_shipping_q3}};
  j["speed_resolved"] = p.speed_resolved;
  j["within_documented_bound"] = p.within_bound;
  if (p.setting.exact_bound)
    j["rounding_bound"] = {{"pixels", p.bound.pixels}, {"conditioned", p.bound.conditioned},
                           {"beyond_bound", p.bound.beyond_bound}, {"worst_x", p.bound.worst_x},
                           {"worst_y", p.bound.worst_y}, {"worst_ratio", p.bound.worst_ratio}};
  else
    j["documented_bound"] = {{"p99_rel", p.setting.p99_bound}, {"hdr_flip_mean", p.setting.hdr_flip_bound}};
  j["max_rel"] = p.compare.max_rel;
  j["p99_rel"] = p.compare.p99_rel;
  j["mean_rel"] = p.compare.mean_rel;
  j["psnr_db"] = finiteOrNull(p.compare.psnr_db);
  j["differing_pixels"] = p.compare.differing_pixels;
  j["ldr_flip_mean"] = p.ldr_flip_mean;
  j["hdr_flip_mean"] = p.hdr_flip_mean;
  j["hdr_flip_p99"] = p.hdr_flip_p99;
  j["hdr_flip_max"] = p.hdr_flip_max;
  j["perm_pixels_differing_from_uber"] = p.perm_pixels_differing < 0 ? nlohmann::json(nullptr) : nlohmann::json(p.perm_pixels_differing);
  j["on_pareto_front"] = p.on_front;
  for (const WorstPixel& w : p.worst)
    j["worst_pixels"].push_back({{"x", w.x}, {"y", w.y}, {"rel", w.rel}, {"reference", {w.reference[0], w.reference[1], w.reference[2]}},
                                 {"test", {w.test[0], w.test[1], w.test[2]}}, {"material", w.material}, {"key", w.key}});
  if (p.worst.empty()) j["worst_pixels"] = nlohmann::json::array();
  return j;
}

std::string csvOf(const std::vector<SceneReport>& scenes) {
  std::ostringstream o;
  o << "scene,setting,shipping,repetitions,median_ms,q1_ms,q3_ms,min_ms,max_ms,vs_shipping_ms,vs_shipping_q1,"
       "vs_shipping_q3,speed_resolved,workers,lit_light_pixels,ns_per_lit_px_core,within_bound,max_rel,p99_rel,psnr_db,ldr_flip_mean,hdr_flip_mean,hdr_flip_p99,perm_px_differing,on_front,worst_x,worst_y,"
       "worst_rel,worst_material,worst_key\n";
  for (const SceneReport& s : scenes)
    for (const ReportPoint& p : s.points) {
      o << s.name << ',' << p.setting.name << ',' << (p.setting.shipping ? 1 : 0) << ',' << p.frame_ms.size() << ','
        << fmt("%.4f", p.median_ms) << ',' << fmt("%.4f", p.q1_ms) << ',' << fmt("%.4f", p.q3_ms) << ','
        << fmt("%.4f", p.min_ms) << ',' << fmt("%.4f", p.max_ms) << ',' << fmt("%.4f", p.vs_shipping_ms) << ','
        << fmt("%.4f", p.vs_shipping_q1) << ',' << fmt("%.4f", p.vs_shipping_q3) << ',' << (p.speed_resolved ? 1 : 0)
        << ',' << p.workers << ',' << p.lit_light_pixels << ',' << fmt("%.4f", p.ns_per_lit_px_core) << ','
        << (p.within_bound ? 1 : 0) << ','
        << fmt("%.6e", p.compare.max_rel) << ',' << fmt("%.6e", p.compare.p99_rel) << ','
        << (std::isfinite(p.compare.psnr_db) ? fmt("%.3f", p.compare.psnr_db) : "inf") << ','
        << fmt("%.6e", p.ldr_flip_mean) << ',' << fmt("%.6e", p.hdr_flip_mean) << ',' << fmt("%.6e", p.hdr_flip_p99) << ','
        << p.perm_pixels_differing << ',' << (p.on_front ? 1 : 0) << ',';
      if (p.worst.empty()) o << ",,,,\n";
      else {
        const WorstPixel& w = p.worst[0];
        o << w.x << ',' << w.y << ',' << fmt("%.6e", w.rel) << ',' << w.material << ",\"" << w.key << "\"\n";
      }
    }
  return o.str();
}

const char* kMaterialNames[] = {"standard", "metallic", "skin", "translucent", "foliage", "emissive"};
std::string materialName(int id) { return id >= 0 && id < 6 ? kMaterialNames[id] : "id " + std::to_string(id); }

std::string pngDataUrl(const FlipMap& m, std::string* err) {
  std::vector<uint8_t> png;
  if (!encodePngRgba(flipMapImage(m), &png, err)) return "";
  return "data:image/png;base64," + base64(png);
}

}  // namespace

std::string paretoSvg(const SceneReport& scene) {
  const double W = 720, H = 420, L = 80, R = 200, T = 30, B = 50;
  double x_lo = 1e300, x_hi = 0, y_hi = 0;
  for (const ReportPoint& p : scene.points) {
    x_lo = std::min(x_lo, p.median_ms);
    x_hi = std::max(x_hi, p.median_ms);
    y_hi = std::max(y_hi, p.hdr_flip_mean);
  }
  if (scene.points.empty()) x_lo = 0;
  const double xpad = std::max(0.05 * (x_hi - x_lo), 0.01 * std::max(x_hi, 1e-3));
  x_lo = std::max(0.0, x_lo - xpad);
  x_hi += xpad;
  if (!(y_hi > 0)) y_hi = 1e-6;
  y_hi *= 1.1;
  auto X = [&](double v) { return L + (v - x_lo) / (x_hi - x_lo) * (W - L - R); };
  auto Y = [&](double v) { return H - B - v / y_hi * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << L << "\" y=\"18\" font-size=\"13\">" << escapeXml(scene.label) << ": time against HDR-FLIP error</text>\n";
  o << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - R << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n";
  o << "<line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n";
  for (int i = 0; i <= 4; ++i) {
    const double xv = x_lo + (x_hi - x_lo) * i / 4, yv = y_hi * i / 4;
    o << "<text x=\"" << X(xv) << "\" y=\"" << H - B + 15 << "\" text-anchor=\"middle\">" << fmt("%.2f", xv) << "</text>\n";
    o << "<text x=\"" << L - 5 << "\" y=\"" << Y(yv) + 4 << "\" text-anchor=\"end\">" << fmt("%.2e", yv) << "</text>\n";
  }
  o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">median frame time (ms), "
    << scene.width << "x" << scene.height << ", " << scene.lights << " lights</text>\n";
  o << "<text transform=\"translate(18," << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">HDR-FLIP mean</text>\n";
  std::vector<const ReportPoint*> front;
  for (const ReportPoint& p : scene.points)
    if (p.on_front) front.push_back(&p);
  std::sort(front.begin(), front.end(), [](const ReportPoint* a, const ReportPoint* b) { return a->median_ms < b->median_ms; });
  if (front.size() > 1) {
    o << "<polyline fill=\"none\" stroke=\"#d33\" stroke-width=\"2\" points=\"";
    for (const ReportPoint* p : front) o << X(p->median_ms) << ',' << Y(p->hdr_flip_mean) << ' ';
    o << "\"/>\n";
  }
  int n = 0;
  for (const ReportPoint& p : scene.points) {
    const double cx = X(p.median_ms), cy = Y(p.hdr_flip_mean);
    o << "<line x1=\"" << X(p.q1_ms) << "\" y1=\"" << cy << "\" x2=\"" << X(p.q3_ms) << "\" y2=\"" << cy
      << "\" stroke=\"#999\"/>\n";
    o << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << (p.setting.shipping ? 6 : 4) << "\" fill=\""
      << (p.on_front ? "#d33" : "#36c") << "\" stroke=\"" << (p.setting.shipping ? "black" : "none") << "\"><title>"
      << escapeXml(p.setting.name) << ": " << fmt("%.3f", p.median_ms) << " ms, HDR-FLIP " << fmt("%.3e", p.hdr_flip_mean)
      << "</title></circle>\n";
    // Labels in the right margin, joined to their points (many points share an error of ~0).
    const double ly = T + 10 + n * ((H - T - B - 10) / std::max<double>(1, double(scene.points.size())));
    o << "<line x1=\"" << cx << "\" y1=\"" << cy << "\" x2=\"" << W - R + 8 << "\" y2=\"" << ly - 4
      << "\" stroke=\"#ccc\" stroke-width=\"0.7\"/>\n";
    o << "<text x=\"" << W - R + 10 << "\" y=\"" << ly << "\" fill=\"" << (p.on_front ? "#d33" : "#36c") << "\">"
      << escapeXml(p.setting.name) << (p.setting.shipping ? " (shipping)" : "") << (p.on_front ? " *" : "") << "</text>\n";
    ++n;
  }
  o << "<text x=\"" << W - R + 10 << "\" y=\"" << H - 20 << "\" fill=\"#555\">red, *: Pareto front; bars: IQR</text>\n";
  o << "</svg>\n";
  return o.str();
}

bool writeErrorReport(const std::string& dir, const std::vector<SceneReport>& scenes,
                      const std::vector<std::string>& notes, std::string* err) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    *err = dir + ": cannot create the directory: " + ec.message();
    return false;
  }
  const std::filesystem::path d(dir);
  nlohmann::json j;
  j["notes"] = notes;
  j["pixels_per_degree"] = flipDefaultPixelsPerDegree();
  // Settings on the front in every scene, and each setting across the scenes.
  const std::vector<SettingSummary> summary = summarizeSettings(scenes);
  std::vector<std::string> everywhere;
  for (const SettingSummary& s : summary) {
    if (s.on_front_everywhere) everywhere.push_back(s.setting);
    j["summary"].push_back({{"setting", s.setting},
                            {"scenes", s.scenes},
                            {"on_front_everywhere", s.on_front_everywhere},
                            {"over_bound_in", s.over_bound_in},
                            {"default_hdr_flip_mean", s.default_hdr_flip},
                            {"default_p99_rel", s.default_p99},
                            {"worst_hdr_flip_mean", s.worst_hdr_flip},
                            {"worst_hdr_flip_scene", s.worst_hdr_flip_scene},
                            {"worst_p99_rel", s.worst_p99},
                            {"worst_p99_scene", s.worst_p99_scene},
                            {"worst_added_hdr_flip_mean", s.worst_added_hdr_flip},
                            {"worst_added_scene", s.worst_added_scene}});
  }
  j["on_front_in_every_scene"] = everywhere;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>tileshade error report</title>\n"
          "<style>body{font-family:sans-serif;margin:20px}table{border-collapse:collapse;font-size:12px}"
          "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}td:first-child{text-align:left}"
          "tr.front td:first-child{color:#d33;font-weight:bold}img{image-rendering:pixelated;max-width:640px}</style>"
          "</head><body>\n<h1>tileshade: speed against error</h1>\n";
  html << "<p>Every setting rendered interleaved with the others (medians, IQR bars), errors against the "
          "double-precision reference (exact specular). HDR-FLIP and LDR-FLIP (compare tonemap) after Andersson et "
          "al. 2020/2021 at " << fmt("%.2f", flipDefaultPixelsPerDegree()) << " pixels per degree.</p>\n";
  html << "<p><b>On the Pareto front in every scene:</b> " << escapeXml(everywhere.empty() ? std::string("none") : [&] {
    std::string s;
    for (const std::string& e : everywhere) s += (s.empty() ? "" : ", ") + e;
    return s;
  }()) << "</p>\n";
  html << "<p>Every setting across the scenes: a setting fine on the default scene can explode on a hard case "
          "(SHADING_REFERENCE §5); its worst scene shows it.</p>\n<table><tr><th>setting</th><th>front everywhere</th>"
          "<th>over its bound in</th><th>HDR-FLIP default</th><th>HDR-FLIP worst (scene)</th>"
          "<th>HDR-FLIP added to shipping, worst (scene)</th><th>p99 rel default</th><th>p99 rel worst (scene)</th></tr>\n";
  for (const SettingSummary& s : summary) {
    std::string over;
    for (const std::string& o : s.over_bound_in) over += (over.empty() ? "" : ", ") + o;
    html << "<tr" << (s.on_front_everywhere ? " class=\"front\"" : "") << "><td>" << escapeXml(s.setting) << "</td><td>"
         << (s.on_front_everywhere ? "yes" : "") << "</td><td>" << (over.empty() ? std::string("none") : "<b>" + escapeXml(over) + "</b>")
         << "</td><td>" << fmt("%.2e", s.default_hdr_flip) << "</td><td>" << fmt("%.2e", s.worst_hdr_flip) << " ("
         << escapeXml(s.worst_hdr_flip_scene) << ")</td><td>" << fmt("%+.2e", s.worst_added_hdr_flip) << " ("
         << escapeXml(s.worst_added_scene) << ")</td><td>" << fmt("%.2e", s.default_p99) << "</td><td>"
         << fmt("%.2e", s.worst_p99) << " (" << escapeXml(s.worst_p99_scene) << ")</td></tr>\n";
  }
  html << "</table>\n";
  for (const std::string& n : notes) html << "<p>Note: " << escapeXml(n) << "</p>\n";
  OutputTransaction tx;
  for (const SceneReport& s : scenes) {
    nlohmann::json js;
    js["name"] = s.name;
    js["label"] = s.label;
    js["width"] = s.width;
    js["height"] = s.height;
    js["lights"] = s.lights;
    js["reference_ms"] = s.reference_seconds * 1e3;
    js["hdr_flip_exposures"] = {{"start", s.exposures.start}, {"stop", s.exposures.stop}, {"count", s.exposures.count}};
    js["worst_setting"] = s.worst_name;
    for (const ReportPoint& p : s.points) js["points"].push_back(pointJson(p));
    j["scenes"].push_back(js);
    const std::string svg = paretoSvg(s);
    if (!tx.stage((d / (s.name + "_pareto.svg")).string(), svg, err)) return false;
    const std::string ship_url = pngDataUrl(s.shipping_map, err), worst_url = pngDataUrl(s.worst_map, err);
    if (ship_url.empty() || worst_url.empty()) return false;
    for (const auto& [file, map] : {std::pair<std::string, const FlipMap*>{s.name + "_flip_shipping.png", &s.shipping_map},
                                    {s.name + "_flip_worst.png", &s.worst_map}}) {
      std::vector<uint8_t> png;
      if (!encodePngRgba(flipMapImage(*map), &png, err)) return false;
      if (!tx.stage((d / file).string(), std::string(png.begin(), png.end()), err)) return false;
    }
    html << "<h2>" << escapeXml(s.label) << "</h2>\n<p>" << s.width << "x" << s.height << ", " << s.lights
         << " lights; reference " << fmt("%.1f", s.reference_seconds * 1e3) << " ms.</p>\n" << svg;
    const size_t reps = s.points.empty() ? 0 : s.points[0].frame_ms.size();
    html << "<p>Speed: " << reps << " interleaved repetitions per setting (after a warm-up round). IQR: the spread of a "
            "setting's frames. vs shipping: median (IQR) of its frame minus the shipping frame of the same round; "
            "<b>not resolved</b> when that IQR contains 0, i.e. the difference is smaller than the spread.</p>\n";
    html << "<table><tr><th>setting</th><th>median ms</th><th>IQR ms</th><th>ns/lit px/core</th><th>vs shipping ms</th>"
            "<th>bound</th><th>max rel</th>"
            "<th>p99 rel</th><th>PSNR dB</th><th>LDR-FLIP</th><th>HDR-FLIP</th><th>HDR-FLIP p99</th><th>perm px != uber</th>"
            "<th>worst pixel (x,y): rel, material, key</th></tr>\n";
    for (const ReportPoint& p : s.points) {
      html << "<tr" << (p.on_front ? " class=\"front\"" : "") << "><td title=\"" << escapeXml(p.setting.what) << "\">"
           << escapeXml(p.setting.name) << (p.setting.shipping ? " (shipping)" : "") << "</td><td>" << fmt("%.3f", p.median_ms)
           << "</td><td>" << fmt("%.3f", p.q1_ms) << "-" << fmt("%.3f", p.q3_ms) << "</td><td>" << fmt("%.3f", p.ns_per_lit_px_core)
           << "</td><td>"
           << (p.setting.shipping ? std::string("-")
                                  : fmt("%+.3f", p.vs_shipping_ms) + " (" + fmt("%+.3f", p.vs_shipping_q1) + ".." +
                                        fmt("%+.3f", p.vs_shipping_q3) + ")" + (p.speed_resolved ? "" : " not resolved"))
           << "</td><td>" << (p.within_bound ? "within" : "<b>over</b>") << "</td><td>" << fmt("%.2e", p.compare.max_rel) << "</td><td>" << fmt("%.2e", p.compare.p99_rel) << "</td><td>"
           << (std::isfinite(p.compare.psnr_db) ? fmt("%.2f", p.compare.psnr_db) : "inf") << "</td><td>"
           << fmt("%.2e", p.ldr_flip_mean) << "</td><td>" << fmt("%.2e", p.hdr_flip_mean) << "</td><td>"
           << fmt("%.2e", p.hdr_flip_p99) << "</td><td>"
           << (p.perm_pixels_differing < 0 ? std::string("-") : std::to_string(p.perm_pixels_differing)) << "</td><td>";
      if (!p.worst.empty()) {
        const WorstPixel& w = p.worst[0];
        html << "(" << w.x << "," << w.y << "): " << fmt("%.2e", w.rel) << ", " << materialName(w.material) << ", "
             << escapeXml(w.key);
      }
      html << "</td></tr>\n";
    }
    html << "</table>\n<p>HDR-FLIP maps: shipping (left), worst setting <i>" << escapeXml(s.worst_name)
         << "</i> (right).</p>\n<img alt=\"FLIP shipping\" src=\"" << ship_url << "\"> <img alt=\"FLIP worst\" src=\""
         << worst_url << "\">\n";
  }
  html << "</body></html>\n";
  if (!tx.stage((d / "report.json").string(), j.dump(1) + "\n", err)) return false;
  if (!tx.stage((d / "points.csv").string(), csvOf(scenes), err)) return false;
  if (!tx.stage((d / "index.html").string(), html.str(), err)) return false;
  return tx.commitAll(err);
}

}  // namespace tileshade::cli
