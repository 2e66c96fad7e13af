#include "xsr/io/write_svg.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "xsr/io/text_io.h"

namespace xsr {
namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string f(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", x);
  return b;
}

// World to image coordinates: uniform scale, y flipped.
struct View {
  Box<2> dom;
  double scale, margin, height;
  double x(double wx) const { return margin + (wx - dom.min()[0]) * scale; }
  double y(double wy) const { return height - margin - (wy - dom.min()[1]) * scale; }
};

template <class Ring>
std::string ring_path(const Ring& r, const View& v) {
  std::string d;
  for (std::size_t i = 0; i < r.size(); ++i)
    d += (i ? " L" : "M") + f(v.x(r[i].x())) + "," + f(v.y(r[i].y()));
  return d.empty() ? d : d + " Z ";
}

std::string shape_path(const MultiPolygon2& m, const View& v) {
  std::string d;
  for (const auto& p : m) {
    d += ring_path(p.outer(), v);
    for (const auto& h : p.inners()) d += ring_path(h, v);
  }
  return d;
}

// The part of the line {o + t·dir} inside the box (Liang-Barsky); false if it misses it.
bool clip_line(const Vec<2>& o, const Vec<2>& dir, const Box<2>& box, Vec<2>& a, Vec<2>& b) {
  double t0 = -HUGE_VAL, t1 = HUGE_VAL;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(dir[k]) < 1e-300) {
      if (o[k] < box.min()[k] || o[k] > box.max()[k]) return false;
      continue;
    }
    double lo = (box.min()[k] - o[k]) / dir[k], hi = (box.max()[k] - o[k]) / dir[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  if (!(t0 <= t1)) return false;
  a = o + t0 * dir;
  b = o + t1 * dir;
  return true;
}

}  // namespace

std::string svg_figure(const MultiPolygon2& reconstruction, const Sections<2>& sections, const Box<2>& domain,
                       const SvgOptions& opt) {
  const Vec<2> size = domain.sizes();
  if (domain.isEmpty() || !(size.minCoeff() > 0) || !size.allFinite())
    throw std::runtime_error("write_svg: the domain is empty or not finite");
  View v;
  v.dom = domain;
  v.margin = opt.margin_px;
  const double inner = std::max(opt.width_px - 2 * opt.margin_px, 1.0);
  v.scale = inner / size[0];
  const double width = inner + 2 * opt.margin_px;
  v.height = size[1] * v.scale + 2 * opt.margin_px;
  // Line widths in pixels, independent of the world's units.
  const double thin = 0.75, outline = 1.5, thick = 3.5;

  std::string o = "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n";
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + f(width) + "\" height=\"" +
       f(v.height) + "\" viewBox=\"0 0 " + f(width) + " " + f(v.height) + "\">\n";
  if (!opt.title.empty()) o += "<title>" + escape(opt.title) + "</title>\n";
  o += "<rect x=\"0\" y=\"0\" width=\"" + f(width) + "\" height=\"" + f(v.height) + "\" fill=\"white\"/>\n";

  const std::string rec = shape_path(reconstruction, v);
  if (!rec.empty())
    o += "<path id=\"reconstruction\" d=\"" + rec + "\" fill=\"#c6dbef\" fill-rule=\"evenodd\" stroke=\"#08519c\" "
         "stroke-width=\"" + f(outline) + "\" stroke-linejoin=\"round\"/>\n";

  // A palette that stays apart in print and for the common colour blindnesses: strong for
  // outlines and intervals, light for fills; by the label's place among the materials.
  static const char* strong[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  static const char* light[] = {"#aec7e8", "#ff9896", "#98df8a", "#c5b0d5", "#ffbb78", "#c49c94", "#f7b6d2", "#9edae5"};
  auto place = [&](int label) {
    for (std::size_t i = 0; i < opt.materials.size(); ++i)
      if (opt.materials[i].first == label) return int(i % 8);
    return -1;
  };
  for (const auto& [label, region] : opt.materials) {
    const std::string d = shape_path(region, v);
    if (d.empty()) continue;
    const int k = place(label);
    o += "<path id=\"label-" + std::to_string(label) + "\" d=\"" + d + "\" fill=\"" + light[k] +
         "\" fill-rule=\"evenodd\" stroke=\"" + strong[k] + "\" stroke-width=\"" + f(outline) +
         "\" stroke-linejoin=\"round\"/>\n";
  }

  if (opt.show_lines) {
    o += "<g id=\"cutting-lines\" stroke=\"#999999\" stroke-width=\"" + f(thin) + "\">\n";
    for (const auto& s : sections.sections) {
      const Vec<2> n = s.normal.normalized();
      Vec<2> a, b;
      if (clip_line(s.origin, Vec<2>(-n[1], n[0]), domain, a, b))
        o += "<line x1=\"" + f(v.x(a[0])) + "\" y1=\"" + f(v.y(a[1])) + "\" x2=\"" + f(v.x(b[0])) + "\" y2=\"" +
             f(v.y(b[1])) + "\"/>\n";
    }
    o += "</g>\n";
  }

  if (opt.reference) {
    const std::string ref = shape_path(*opt.reference, v);
    if (!ref.empty())
      o += "<path id=\"reference\" d=\"" + ref + "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"" + f(outline) +
           "\" stroke-dasharray=\"6,4\"/>\n";
  }

  o += "<g id=\"intervals\" stroke=\"#d62728\" stroke-width=\"" + f(thick) + "\" stroke-linecap=\"round\" fill=\"#d62728\">\n";
  for (const auto& s : sections.sections)
    for (std::size_t ci = 0; ci < s.contours.size(); ++ci) {
      const auto& c = s.contours[ci];
      if (c.rows() != 2) continue;
      const int k = place(s.label(ci));
      const std::string colour = k >= 0 ? std::string(" stroke=\"") + strong[k] + "\" fill=\"" + strong[k] + "\"" : "";
      if (k >= 0) o += "<g" + colour + ">\n";
      o += "<line x1=\"" + f(v.x(c(0, 0))) + "\" y1=\"" + f(v.y(c(0, 1))) + "\" x2=\"" + f(v.x(c(1, 0))) +
           "\" y2=\"" + f(v.y(c(1, 1))) + "\"/>\n";
      for (int e = 0; e < 2; ++e)
        o += "<circle cx=\"" + f(v.x(c(e, 0))) + "\" cy=\"" + f(v.y(c(e, 1))) + "\" r=\"" + f(thick) +
             "\" stroke=\"none\"/>\n";
      if (k >= 0) o += "</g>\n";
    }
  o += "</g>\n";

  o += "<rect id=\"domain\" x=\"" + f(v.x(domain.min()[0])) + "\" y=\"" + f(v.y(domain.max()[1])) + "\" width=\"" +
       f(size[0] * v.scale) + "\" height=\"" + f(size[1] * v.scale) + "\" fill=\"none\" stroke=\"#444444\" "
       "stroke-width=\"" + f(thin) + "\"/>\n";
  return o + "</svg>\n";
}

void write_svg(const std::string& path, const MultiPolygon2& reconstruction, const Sections<2>& sections,
               const Box<2>& domain, const SvgOptions& options) {
  detail::write_text(path, svg_figure(reconstruction, sections, domain, options));
}

}  // namespace xsr
