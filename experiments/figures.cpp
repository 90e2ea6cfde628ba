// figures: the paper's Figures 1 and 5, an Apollonius diagram and a diagram of ellipses and
// support curves, regenerated as SVG (scripts/reproduce.sh converts them to PNG).
//
//   figures [--quick] [--out DIR] [--paper-dir DIR]
//
// The scenes are named by papers/emm2013/settings.json ("figures"), with the paper's domain,
// eps and max box; each scene is written beside its picture (so `algvor diagram` can redraw
// it). A figure's scene is either random_scene_json(type, n, seed, domain), with the circles'
// radii multiplied by `radius_scale` when given (a power of two keeps them exact), or the
// `sites` listed in the settings.
// - fig1-anisotropic-boxes-{paper,default}.svg: the anisotropic diagram with the leaves of
//   the subdivision overlaid, coloured by their number of fields (the SVG writer's --svg-boxes
//   overlay), for the paper's Algorithms 1-2 and for the default mode.
// - fig5-mixed-offsets.svg: the mixed diagram (anisotropic, l_2, l_4, l_6 sites) with offset
//   curves in red: inside the cell of site i, the curves f_i = (k h)^d_i, k = 1, 2, ..., where
//   d_i is the degree of f_i (every field of that scene is homogeneous about its site), so
//   they are level sets of the lower envelope, spaced by h in the site's own distance. They are
//   traced by marching squares on a grid of the fields' value enclosures (midpoints) with a
//   2-pixel step; a piece of curve is kept when the lower envelope at its midpoint is f_i.
// - apollonius.svg: circles drawn with their cells; figures.md counts the circles that lie
//   inside another one (such a circle's distance is never the smallest: its cell must be
//   empty) beside the empty cells the diagram has.
// - ellipses.svg: ellipses and support curves drawn with their cells (one ellipse lies inside
//   a support curve: its cell must be empty). `--quick` keeps the first `quick_sites` sites
//   (the implicit meshing takes seconds a site).
// Every diagram is checked by verify_diagram (20000 samples, seed 1) and the result reported.
// A scene the library refuses is reported as pending with the refusal, word for word.
// Output: the SVGs, the scenes, and figures.md (one section per figure: what it shows, the
// scene, the statistics, or why it is pending). Exit status: 0 done (pending figures
// included), 2 bad usage or settings, 1 failure.
#include "experiments/harness.hpp"

#include "src/fields/field.hpp"
#include "src/io/files.hpp"
#include "src/io/svg.hpp"
#include "src/io/verify.hpp"
#include "src/scene/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

using namespace algvor;
using namespace algvor::experiments;
using nlohmann::json;

namespace {

struct Settings {
    std::array<double, 4> domain{};
    double eps = 0, max_box = 0;
};

std::string stats_line(const Diagram& d) {
    long nonempty = 0;
    for (const Cell& c : d.cells)
        nonempty += c.polygons.empty() ? 0 : 1;
    return format("%zu sites (%ld non-empty cells), %zu edges, %zu vertices; boxes %ld, leaves "
                  "%ld, graph_boxes %ld, max depth %d, unresolved %ld, escalations %ld/%ld; "
                  "%.2f s",
                  d.cells.size(), nonempty, d.edges.size(), d.vertices.size(), d.stats.boxes,
                  d.stats.leaves, d.stats.graph_boxes, d.stats.max_depth, d.stats.unresolved,
                  d.stats.escalations_ball, d.stats.escalations_exact, d.stats.time_total);
}

// The pixel transform of to_svg (src/io/svg.cpp): the longer side gets `width` pixels, a
// margin of round(0.025 width) around, y axis up.
struct View {
    double x0, y1, scale, margin;
    double X(double x) const { return margin + (x - x0) * scale; }
    double Y(double y) const { return margin + (y1 - y) * scale; }
};

// Offset curves of every site inside its cell, as one SVG group.
std::string offset_curves(const Scene& scene, const std::array<double, 4>& dom, double step,
                          int width) {
    const FieldSet fs = make_fields(scene, false);
    const std::size_t nf = fs.fields.size();
    std::vector<int> degree(nf);
    for (std::size_t i = 0; i < nf; ++i)
        degree[i] = std::max(fs.fields[i]->degree(0), fs.fields[i]->degree(1));
    const double dx = dom[1] - dom[0], dy = dom[3] - dom[2];
    const double scale = width / std::max(dx, dy);
    const View v{dom[0], dom[3], scale, std::round(0.025 * width)};
    const double h = 2 / scale; // grid step: 2 pixels
    const int nx = int(std::ceil(dx / h)), ny = int(std::ceil(dy / h));
    auto gx = [&](int i) { return std::min(dom[1], dom[0] + i * h); };
    auto gy = [&](int j) { return std::min(dom[3], dom[2] + j * h); };

    // Values of every field at every node, and the lower envelope's site there.
    auto at = [&](int i, int j) { return std::size_t(j) * std::size_t(nx + 1) + std::size_t(i); };
    std::vector<double> val(std::size_t(nx + 1) * std::size_t(ny + 1) * nf);
    std::vector<int> arg(std::size_t(nx + 1) * std::size_t(ny + 1));
    auto argmin_at = [&](double x, double y, double* out) {
        int best = -1;
        double bv = std::numeric_limits<double>::infinity();
        for (int s : fs.participants) {
            const double f = fs.fields[std::size_t(s)]->value(x, y).mid();
            if (out)
                out[s] = f;
            if (f < bv)
                bv = f, best = s;
        }
        return best;
    };
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
            arg[at(i, j)] = argmin_at(gx(i), gy(j), &val[at(i, j) * nf]);

    // g_i = f_i^(1/d_i): the site's own distance; its level sets k*step are the offsets.
    auto g = [&](std::size_t node, int s) {
        return std::pow(std::max(0.0, val[node * nf + std::size_t(s)]),
                        1.0 / degree[std::size_t(s)]);
    };
    std::string path;
    long pieces = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::size_t c[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
            const double cx[4] = {gx(i), gx(i + 1), gx(i + 1), gx(i)};
            const double cy[4] = {gy(j), gy(j), gy(j + 1), gy(j + 1)};
            const bool pure =
                arg[c[0]] == arg[c[1]] && arg[c[0]] == arg[c[2]] && arg[c[0]] == arg[c[3]];
            std::vector<int> sites;
            for (std::size_t k : c)
                if (std::find(sites.begin(), sites.end(), arg[k]) == sites.end())
                    sites.push_back(arg[k]);
            for (int s : sites) {
                double gv[4];
                for (int k = 0; k < 4; ++k)
                    gv[k] = g(c[k], s);
                const double lo = *std::min_element(gv, gv + 4), hi = *std::max_element(gv, gv + 4);
                for (int level = std::max(1, int(std::ceil(lo / step))); level * step <= hi;
                     ++level) {
                    const double z = level * step;
                    // Crossings on the four sides, in order; pairs make segments.
                    double px[4], py[4];
                    int m = 0;
                    for (int k = 0; k < 4; ++k) {
                        const int k1 = (k + 1) % 4;
                        const double a = gv[k] - z, b = gv[k1] - z;
                        if ((a < 0) != (b < 0)) {
                            const double t = a / (a - b);
                            px[m] = cx[k] + t * (cx[k1] - cx[k]);
                            py[m] = cy[k] + t * (cy[k1] - cy[k]);
                            ++m;
                        }
                    }
                    for (int k = 0; k + 1 < m; k += 2) {
                        if (!pure && argmin_at(0.5 * (px[k] + px[k + 1]), 0.5 * (py[k] + py[k + 1]),
                                               nullptr) != s)
                            continue;
                        path += format("M%.1f %.1fL%.1f %.1f", v.X(px[k]), v.Y(py[k]),
                                       v.X(px[k + 1]), v.Y(py[k + 1]));
                        ++pieces;
                    }
                }
            }
        }
    return format("<g id=\"offsets\"><title>offset curves: level sets of the lower envelope, "
                  "step %g in each site's distance (%ld pieces)</title>\n",
                  step, pieces) +
           "<path fill=\"none\" stroke=\"#d00000\" stroke-width=\"0.7\" d=\"" + path + "\"/></g>\n";
}

std::string insert_before_end(std::string svg, const std::string& group) {
    const std::size_t at = svg.rfind("</svg>");
    if (at == std::string::npos)
        throw std::runtime_error("SVG writer output has no </svg>");
    svg.insert(at, group);
    return svg;
}

struct Figure {
    std::string key, file, what, status;
};

/// The scene text of figure `f` (see the file's comment); `described` says where it came from.
std::string figure_scene(const std::string& key, const json& f, const Settings& st, bool quick,
                         std::string& described) {
    if (f.contains("sites")) {
        json sites = f.at("sites");
        const long keep = quick ? f.value("quick_sites", long(sites.size())) : long(sites.size());
        described = "the sites of `settings.json`, `figures." + key + ".sites`";
        if (keep < long(sites.size())) {
            sites.erase(sites.begin() + keep, sites.end());
            described += format(", its first %ld in quick mode", keep);
        }
        json scene = {{"domain", st.domain}, {"sites", sites}};
        return scene.dump(1) + "\n";
    }
    const std::string type = f.at("type").get<std::string>();
    const long n = f.at("n").get<long>();
    const auto seed = f.at("seed").get<std::uint64_t>();
    std::string text = random_scene_json(type, n, seed, st.domain);
    described = format("`algvor random --type %s --n %ld --seed %llu`", type.c_str(), n,
                       static_cast<unsigned long long>(seed));
    if (f.contains("radius_scale")) {
        const double k = f.at("radius_scale").get<double>();
        json scene = json::parse(text);
        for (json& site : scene.at("sites"))
            if (site.contains("r"))
                site["r"] = site["r"].get<double>() * k;
        text = scene.dump(1) + "\n";
        described += format(", every radius multiplied by %g", k);
    }
    return text;
}

/// For circle scenes: how many circles lie inside another (closed disks, in doubles: an exact
/// tie would make the count uncertain, and is said), how many of those have empty cells, and
/// how many cells are empty.
std::string hidden_circles(const Scene& scene, const Diagram& d) {
    std::vector<std::array<double, 3>> c;
    for (const Site& s : scene.sites) {
        if (s.type != SiteType::circle)
            return "";
        const ImplicitSite& im = *s.implicit;
        c.push_back({im.cx.to_double_down(), im.cy.to_double_down(), im.r.to_double_down()});
    }
    long nested = 0, nested_empty = 0, empty = 0, close = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        bool inside = false;
        for (std::size_t j = 0; j < c.size(); ++j) {
            if (i == j)
                continue;
            const double gap = c[j][2] - c[i][2] - std::hypot(c[i][0] - c[j][0], c[i][1] - c[j][1]);
            inside = inside || gap >= 0;
            close += std::abs(gap) < 1e-9 ? 1 : 0;
        }
        const bool e = d.cells[i].polygons.empty();
        empty += e ? 1 : 0;
        nested += inside ? 1 : 0;
        nested_empty += inside && e ? 1 : 0;
    }
    return format("%ld circles lie inside another circle, %ld of them with an empty cell; %ld "
                  "cells are empty in all%s.",
                  nested, nested_empty, empty,
                  close ? format(" (%ld pairs of circles nearly tangent inside: the count may "
                                 "be off by them)",
                                 close)
                                .c_str()
                        : "");
}

} // namespace

int main(int argc, char** argv) {
    std::string out = "out/figures", pdir = paper_dir();
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc)
            out = argv[++i];
        else if (a == "--paper-dir" && i + 1 < argc)
            pdir = argv[++i];
        else if (a == "--quick")
            quick = true;
        else {
            std::fprintf(stderr, "usage: figures [--quick] [--out DIR] [--paper-dir DIR]\n");
            return 2;
        }
    }
    elapsed();
    Settings st;
    json figs;
    try {
        const json settings = read_settings(pdir + "/settings.json");
        const json& s = settings.at("stated");
        for (std::size_t k = 0; k < 4; ++k)
            st.domain[k] = s.at("domain").at(k).get<double>();
        st.eps = s.at("eps").get<double>();
        st.max_box = s.at("max_box").get<double>();
        figs = settings.at("figures");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "figures: error: %s: %s\n", (pdir + "/settings.json").c_str(),
                     e.what());
        return 2;
    }

    try {
        std::filesystem::create_directories(out);
        const Machine m = machine();
        std::string md;
        md += format("Made %s by `figures%s` at algvor `%s`; eps %g, max box %g, domain [%g, %g] "
                     "x [%g, %g].\n\n",
                     m.date.c_str(), quick ? " --quick" : "", m.revision.c_str(), st.eps,
                     st.max_box, st.domain[0], st.domain[1], st.domain[2], st.domain[3]);
        md += format("Regenerated by `bash scripts/reproduce.sh%s --parts figures` (SVG by "
                     "`figures`, PNG by `rsvg-convert -w 1000`).\n\n",
                     quick ? " --quick" : "");
        for (const char* key : {"fig1", "fig5", "apollonius", "ellipses"}) {
            const json& f = figs.at(key);
            const std::string what = f.at("what").get<std::string>();
            md += "### " + what + "\n\n";
            std::fprintf(stderr, "figures: %s ...\n", key);
            std::string text, described;
            Scene scene;
            try {
                text = figure_scene(key, f, st, quick, described);
                scene = parse_scene(text);
            } catch (const std::exception& e) {
                md += format("**Pending**: the scene (%s) is refused by this build of the "
                             "library: \"%s\". No picture is made until the library accepts "
                             "it.\n\n",
                             described.c_str(), e.what());
                std::fprintf(stderr, "figures: %s pending: %s\n", key, e.what());
                continue;
            }
            const std::string scene_file = std::string(key) + "-scene.json";
            write_file_atomically(out + "/" + scene_file, text);
            const std::string k = key;
            const std::string redraw = k == "fig1" ? " --svg-boxes --svg fig1.svg` (and `--paper`)"
                                       : k == "fig5" ? " --svg fig5.svg` (without the offsets)"
                                                     : " --svg " + k + ".svg`";
            md += format("Scene: `%s` (%s); redraw it with `algvor diagram %s -o %s.geojson%s.\n\n",
                         scene_file.c_str(), described.c_str(), scene_file.c_str(), key,
                         redraw.c_str());
            if (f.contains("shows"))
                md += f.at("shows").get<std::string>() + "\n\n";
            const std::vector<bool> modes = std::string(key) == "fig1"
                                                ? std::vector<bool>{true, false}
                                                : std::vector<bool>{false};
            for (const bool paper_mode : modes) {
                DiagramOptions o = table1_options(st.eps, st.max_box, paper_mode);
                o.keep_leaves = std::string(key) == "fig1";
                Diagram d;
                try {
                    d = compute_diagram(scene, o);
                } catch (const std::exception& e) {
                    md += format("**Pending**: compute_diagram refused the scene: \"%s\".\n\n",
                                 e.what());
                    std::fprintf(stderr, "figures: %s pending: %s\n", key, e.what());
                    continue;
                }
                SvgOptions so;
                so.boxes = o.keep_leaves;
                std::string svg = to_svg(d, scene, so);
                std::string file;
                if (std::string(key) == "fig1") {
                    file =
                        std::string("fig1-anisotropic-boxes-") + (paper_mode ? "paper" : "default");
                } else if (std::string(key) == "fig5") {
                    file = "fig5-mixed-offsets";
                    svg = insert_before_end(svg, offset_curves(scene, st.domain,
                                                               f.at("offset_step").get<double>(),
                                                               so.width));
                } else {
                    file = key;
                }
                write_file_atomically(out + "/" + file + ".svg", svg);
                const VerifyReport check = verify_diagram(scene, d, 20000, 1);
                md += format("![%s](%s.png)\n\n`%s.svg` (%s mode): %s. `verify` (20000 samples): "
                             "%s.",
                             file.c_str(), file.c_str(), file.c_str(),
                             paper_mode ? "`--paper`" : "default", stats_line(d).c_str(),
                             summary(check).c_str());
                const std::string hidden = hidden_circles(scene, d);
                md += (hidden.empty() ? "" : " " + hidden) + "\n\n";
                std::fprintf(stderr, "figures: wrote %s/%s.svg (%.1f s elapsed)\n", out.c_str(),
                             file.c_str(), elapsed());
            }
        }
        write_file_atomically(out + "/figures.md", md);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "figures: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
