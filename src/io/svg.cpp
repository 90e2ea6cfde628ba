#include "src/io/svg.hpp"

#include <algorithm>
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
