#include "src/io/svg.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <unordered_map>

namespace algvor {

namespace {

// ColorBrewer "Set3" (its pale yellow, too close to the other yellow, replaced by Set2's tan):
// 12 pastel colours that stay apart from each other and from the dark edges drawn over them.
constexpr std::array<const char*, 12> palette = {"#8dd3c7", "#e5c494", "#bebada", "#fb8072",
                                                 "#80b1d3", "#fdb462", "#b3de69", "#fccde5",
                                                 "#d9d9d9", "#bc80bd", "#ccebc5", "#ffed6f"};
constexpr int palette_size = int(palette.size());

/// Leaf outline colours by number of active fields: 1, 2, 3, 4+.
constexpr std::array<const char*, 4> box_colours = {"#8a8a8a", "#1f5fd1", "#1a9a3a", "#d62728"};

std::uint64_t mix(std::uint64_t x) { // splitmix64's finaliser
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

class Out {
  public:
    void raw(std::string_view s) { s_.append(s); }
    /// A pixel coordinate with two decimals (a hundredth of a pixel is plenty).
    void px(double v) {
        if (!std::isfinite(v))
            v = 0;
        v = std::round(v * 100) / 100;
        if (v == 0)
            v = 0;
        char buf[40];
        const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
        // trim trailing zeros: "12.50" -> "12.5", "3.00" -> "3"
        char* end = r.ptr;
        while (end > buf && end[-1] == '0')
            --end;
        if (end > buf && end[-1] == '.')
            --end;
        s_.append(buf, end);
    }
    void integer(long v) {
        char buf[24];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        s_.append(buf, r.ptr);
    }
    std::string take() { return std::move(s_); }

  private:
    std::string s_;
};

struct View {
    double x0, y1, scale, margin;
    double X(double x) const { return margin + (x - x0) * scale; }
    double Y(double y) const { return margin + (y1 - y) * scale; } // y axis up
};

void ring_path(Out& o, const View& v, const Ring& r) {
    const auto& p = r.pts;
    std::size_t n = p.size();
    if (n >= 2 && p.front() == p.back())
        --n; // Z closes it
    if (n < 3)
        return;
    for (std::size_t i = 0; i < n; ++i) {
        o.raw(i == 0 ? "M" : "L");
        o.px(v.X(p[i][0]));
        o.raw(" ");
        o.px(v.Y(p[i][1]));
    }
    o.raw("Z");
}

/// The closed polyline of points pt(t), t in [0, 2 pi), with about 2 pixels between points
/// (`pixels`: the curve's length in pixels, estimated by the caller).
template <class Point>
void closed_curve(Out& o, const View& v, double pixels, Point pt) {
    const int n = int(std::clamp(std::ceil(pixels / 2), 48.0, 4096.0));
    constexpr double two_pi = 6.283185307179586;
    for (int i = 0; i < n; ++i) {
        const std::array<double, 2> p = pt(two_pi * i / n);
        o.raw(i == 0 ? "M" : "L");
        o.px(v.X(p[0]));
        o.raw(" ");
        o.px(v.Y(p[1]));
    }
    o.raw("Z");
}

double to_double(const Rational& q) { return 0.5 * (q.to_double_down() + q.to_double_up()); }

/// Circles (r > 0) as circles, ellipses as their rotated outlines, support curves as the
/// envelope c + h(t) n(t) + h'(t) n'(t) of their support lines (n(t) = (cos t, sin t); a point
/// of the curve since h + h'' > 0), clipped to the domain (`width` x `height` pixels inside the
/// margin); `implicit` sites have no curve of their own to draw.
void site_shapes(Out& o, const View& v, const Scene& scene, double width, double height) {
    std::string circles;
    Out curves;
    for (const Site& s : scene.sites) {
        if (!s.implicit)
            continue;
        const ImplicitSite& im = *s.implicit;
        const double cx = to_double(im.cx), cy = to_double(im.cy);
        if (s.type == SiteType::circle) {
            const double r = to_double(im.r);
            if (!(r > 0))
                continue;
            Out c;
            c.raw("<circle cx=\"");
            c.px(v.X(cx));
            c.raw("\" cy=\"");
            c.px(v.Y(cy));
            c.raw("\" r=\"");
            c.px(r * v.scale);
            c.raw("\"/>\n");
            circles += c.take();
        } else if (s.type == SiteType::ellipse) {
            const double a = to_double(im.a), b = to_double(im.b);
            const double rc = to_double(im.rc), rs = to_double(im.rs);
            closed_curve(curves, v, 6.3 * a * v.scale, [&](double t) {
                const double ex = a * std::cos(t), ey = b * std::sin(t);
                return std::array<double, 2>{cx + rc * ex - rs * ey, cy + rs * ex + rc * ey};
            });
        } else if (s.type == SiteType::support) {
            std::vector<double> f;
            for (const Rational& q : im.fourier)
                f.push_back(to_double(q));
            // h(t) and h'(t) from f0 + sum_k (f(2k-1) cos kt + f(2k) sin kt).
            auto point = [&](double t) {
                double h = f[0], dh = 0;
                for (std::size_t k = 1; 2 * k < f.size(); ++k) {
                    const double c = std::cos(double(k) * t), sn = std::sin(double(k) * t);
                    h += f[2 * k - 1] * c + f[2 * k] * sn;
                    dh += double(k) * (f[2 * k] * c - f[2 * k - 1] * sn);
                }
                const double nx = std::cos(t), ny = std::sin(t);
                return std::array<double, 2>{cx + h * nx - dh * ny, cy + h * ny + dh * nx};
            };
            // The curve's length is the integral of h + h'' over a turn: 2 pi f0.
            closed_curve(curves, v, 6.3 * f[0] * v.scale, point);
        }
    }
    std::string path = curves.take();
    if (circles.empty() && path.empty())
        return;
    o.raw("<clipPath id=\"domain\"><rect x=\"");
    o.px(v.margin);
    o.raw("\" y=\"");
    o.px(v.margin);
    o.raw("\" width=\"");
    o.px(width);
    o.raw("\" height=\"");
    o.px(height);
    o.raw("\"/></clipPath>\n<g id=\"shapes\" clip-path=\"url(#domain)\" fill=\"none\" "
          "stroke=\"#333\" stroke-width=\"0.7\">\n");
    o.raw(circles);
    if (!path.empty()) {
        o.raw("<path d=\"");
        o.raw(path);
        o.raw("\"/>\n");
    }
    o.raw("</g>\n");
}

} // namespace

std::vector<int> cell_colours(const Diagram& d) {
    const std::size_t n = d.cells.size();
    // Adjacency between positions in d.cells, through the edges' sites.
    std::unordered_map<int, std::size_t> pos;
    for (std::size_t i = 0; i < n; ++i)
        pos.emplace(d.cells[i].site, i);
    std::vector<std::vector<std::size_t>> adj(n);
    for (const Edge& e : d.edges) {
        const auto a = pos.find(e.sites[0]), b = pos.find(e.sites[1]);
        if (a == pos.end() || b == pos.end() || a->second == b->second)
            continue;
        adj[a->second].push_back(b->second);
        adj[b->second].push_back(a->second);
    }
    for (auto& l : adj) {
        std::sort(l.begin(), l.end());
        l.erase(std::unique(l.begin(), l.end()), l.end());
    }

    // Smallest-last order (repeatedly remove a cell of least remaining degree), then colour in
    // reverse removal order: each cell then has at most "degeneracy" coloured neighbours (<= 5 on a
    // planar adjacency).
    std::vector<std::size_t> deg(n);
    std::size_t maxdeg = 0;
    for (std::size_t i = 0; i < n; ++i)
        maxdeg = std::max(maxdeg, deg[i] = adj[i].size());
    std::vector<std::vector<std::size_t>> bucket(maxdeg + 1);
    for (std::size_t i = n; i-- > 0;)
        bucket[deg[i]].push_back(i); // deterministic order
    std::vector<char> removed(n, 0);
    std::vector<std::size_t> order;
    order.reserve(n);
    std::size_t low = 0;
    while (order.size() < n) {
        while (bucket[low].empty())
            ++low;
        const std::size_t i = bucket[low].back();
        bucket[low].pop_back();
        if (removed[i] || deg[i] != low)
            continue; // stale entry
        removed[i] = 1;
        order.push_back(i);
        for (std::size_t j : adj[i])
            if (!removed[j]) {
                --deg[j];
                bucket[deg[j]].push_back(j);
                low = std::min(low, deg[j]);
            }
    }

    std::vector<int> colour(n, -1);
    for (std::size_t k = n; k-- > 0;) {
        const std::size_t i = order[k];
        std::array<int, palette_size> used{};
        for (std::size_t j : adj[i])
            if (colour[j] >= 0)
                ++used[std::size_t(colour[j])];
        // Start at a colour drawn from the site number, so that colours spread over the
        // palette, and take the first one no neighbour has (else the least used).
        const int start = int(mix(std::uint64_t(d.cells[i].site)) % palette_size);
        int best = start;
        for (int t = 0; t < palette_size; ++t) {
            const int c = (start + t) % palette_size;
            if (used[std::size_t(c)] < used[std::size_t(best)])
                best = c;
            if (used[std::size_t(c)] == 0) {
                best = c;
                break;
            }
        }
        colour[i] = best;
    }
    return colour;
}

std::string to_svg(const Diagram& d, const Scene& scene, const SvgOptions& options) {
    const double xmin = d.domain[0], xmax = d.domain[1], ymin = d.domain[2], ymax = d.domain[3];
    const double width = std::max(16, options.width);
    const double dx = xmax > xmin ? xmax - xmin : 1, dy = ymax > ymin ? ymax - ymin : 1;
    // The longer side gets `width` pixels.
    const double scale = width / std::max(dx, dy);
    const double margin = std::round(0.025 * width);
    const View v{xmin, ymax, scale, margin};
    const double W = std::ceil(dx * scale + 2 * margin), H = std::ceil(dy * scale + 2 * margin);

    Out o;
    o.raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"");
    o.px(W);
    o.raw("\" height=\"");
    o.px(H);
    o.raw("\" viewBox=\"0 0 ");
    o.px(W);
    o.raw(" ");
    o.px(H);
    o.raw("\">\n<title>algvor diagram: ");
    o.integer(long(d.cells.size()));
    o.raw(" cells</title>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");

    // Cells: one path per cell, holes by the even-odd rule. A hairline stroke in the fill
    // colour hides the anti-aliasing seams between neighbouring cells.
    const std::vector<int> colour = cell_colours(d);
    o.raw(
        "<g id=\"cells\" fill-rule=\"evenodd\" stroke-width=\"0.5\" stroke-linejoin=\"round\">\n");
    for (std::size_t i = 0; i < d.cells.size(); ++i) {
        const Cell& c = d.cells[i];
        if (c.polygons.empty())
            continue;
        const char* col = palette[std::size_t(colour[i])];
        o.raw("<path fill=\"");
        o.raw(col);
        o.raw("\" stroke=\"");
        o.raw(col);
        o.raw("\" d=\"");
        for (const Polygon& p : c.polygons) {
            ring_path(o, v, p.outer);
            for (const Ring& h : p.holes)
                ring_path(o, v, h);
        }
        o.raw("\"><title>site ");
        o.integer(c.site);
        o.raw("</title></path>\n");
    }
    o.raw("</g>\n");

    // The domain's outline.
    o.raw("<rect x=\"");
    o.px(v.X(xmin));
    o.raw("\" y=\"");
    o.px(v.Y(ymax));
    o.raw("\" width=\"");
    o.px(dx * scale);
    o.raw("\" height=\"");
    o.px(dy * scale);
    o.raw("\" fill=\"none\" stroke=\"#444\" stroke-width=\"1\"/>\n");

    if (options.boxes && !d.leaves.empty()) {
        // One path per colour: thin outlines of the leaves.
        o.raw("<g id=\"boxes\" fill=\"none\" stroke-width=\"0.4\">\n");
        for (int k = 0; k < 4; ++k) {
            bool any = false;
            for (const LeafBox& b : d.leaves) {
                const int f = std::clamp(b.fields, 1, 4) - 1;
                if (f != k)
                    continue;
                if (!any) {
                    o.raw("<path stroke=\"");
                    o.raw(box_colours[std::size_t(k)]);
                    o.raw("\" d=\"");
                    any = true;
                }
                o.raw("M");
                o.px(v.X(b.x0));
                o.raw(" ");
                o.px(v.Y(b.y0));
                o.raw("H");
                o.px(v.X(b.x1));
                o.raw("V");
                o.px(v.Y(b.y1));
                o.raw("H");
                o.px(v.X(b.x0));
                o.raw("Z");
            }
            if (any)
                o.raw("\"/>\n");
        }
        o.raw("</g>\n");
    }

    // Implicit sites' own curves, under the edges: what the distances are measured from.
    site_shapes(o, v, scene, dx * scale, dy * scale);

    // Edges: one path of polylines.
    if (!d.edges.empty()) {
        o.raw("<path id=\"edges\" fill=\"none\" stroke=\"#222\" stroke-width=\"0.9\" "
              "stroke-linejoin=\"round\" stroke-linecap=\"round\" d=\"");
        for (const Edge& e : d.edges) {
            for (std::size_t i = 0; i < e.pts.size(); ++i) {
                o.raw(i == 0 ? "M" : "L");
                o.px(v.X(e.pts[i][0]));
                o.raw(" ");
                o.px(v.Y(e.pts[i][1]));
            }
        }
        o.raw("\"/>\n");
    }

    // Sites: crosses where a site has a location inside the drawn area.
    const double arm = std::max(2.0, width / 300);
    bool any_site = false;
    for (const Site& s : scene.sites) {
        if (!s.location)
            continue;
        const double X = v.X((*s.location)[0]), Y = v.Y((*s.location)[1]);
        if (!(X >= 0 && X <= W && Y >= 0 && Y <= H))
            continue;
        if (!any_site) {
            o.raw("<path id=\"sites\" fill=\"none\" stroke=\"#000\" stroke-width=\"0.8\" d=\"");
            any_site = true;
        }
        o.raw("M");
        o.px(X - arm);
        o.raw(" ");
        o.px(Y);
        o.raw("h");
        o.px(2 * arm);
        o.raw("M");
        o.px(X);
        o.raw(" ");
        o.px(Y - arm);
        o.raw("v");
        o.px(2 * arm);
    }
    if (any_site)
        o.raw("\"/>\n");

    // Vertices: dots; unresolved ones red and larger, drawn last so that they show.
    const double r = std::max(1.2, width / 450);
    for (int pass = 0; pass < 2; ++pass) {
        const bool unresolved = pass == 1;
        bool any = false;
        for (const Vertex& x : d.vertices) {
            if ((x.certificate == Certificate::unresolved) != unresolved)
                continue;
            if (!any) {
                o.raw(unresolved ? "<g id=\"unresolved\" fill=\"#e00000\">\n"
                                 : "<g id=\"vertices\" fill=\"#111\">\n");
                any = true;
            }
            o.raw("<circle cx=\"");
            o.px(v.X(x.p[0]));
            o.raw("\" cy=\"");
            o.px(v.Y(x.p[1]));
            o.raw("\" r=\"");
            o.px(unresolved ? 2 * r : r);
            o.raw("\"/>\n");
        }
        if (any)
            o.raw("</g>\n");
    }

    o.raw("</svg>\n");
    return o.take();
}

} // namespace algvor
