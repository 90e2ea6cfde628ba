// figures: the paper's Figures 1 and 5, an Apollonius diagram and a diagram of ellipses,
// regenerated as SVG (scripts/reproduce.sh converts them to PNG).
//
//   figures [--out DIR] [--paper-dir DIR]
//
// The scenes are random_scene_json(type, n, seed, domain) as papers/emm2013/settings.json
// ("figures") names them, with the paper's domain, eps and max box; each scene is written
// beside its picture (so `algvor diagram` can redraw it).
// - fig1-anisotropic-boxes-{paper,default}.svg: the anisotropic diagram with the leaves of
//   the subdivision overlaid, coloured by their number of fields (the SVG writer's --svg-boxes
//   overlay), for the paper's Algorithms 1-2 and for the default mode.
// - fig5-mixed-offsets.svg: the mixed diagram (anisotropic, l_2, l_4, l_6 sites) with offset
//   curves in red: inside the cell of site i, the curves f_i = (k h)^d_i, k = 1, 2, ..., where
//   d_i is the degree of f_i (every field of that scene is homogeneous about its site), so
//   they are level sets of the lower envelope, spaced by h in the site's own distance. They are
//   traced by marching squares on a grid of the fields' value enclosures (midpoints) with a
//   2-pixel step; a piece of curve is kept when the lower envelope at its midpoint is f_i.
// - apollonius.svg, ellipses.svg: when the library cannot draw these scenes, or the `algvor`
//   command line refuses to compute their diagrams (the implicit fields' meshing is not there
//   yet), no picture is made and the refusal is reported, word for word, as pending. Every
//   figure's scene passes that same check (cli_refusal) before it is drawn.
// Output: the SVGs, the scenes, and figures.md (one section per figure: what it shows, the
// scene, the statistics, or why it is pending). Exit status: 0 done (pending figures
// included), 2 bad usage or settings, 1 failure.
#include "experiments/harness.hpp"

#include "src/fields/field.hpp"
#include "src/io/files.hpp"
#include "src/io/svg.hpp"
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

} // namespace

int main(int argc, char** argv) {
    std::string out = "out/figures", pdir = paper_dir();
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc)
            out = argv[++i];
        else if (a == "--paper-dir" && i + 1 < argc)
            pdir = argv[++i];
        else {
            std::fprintf(stderr, "usage: figures [--out DIR] [--paper-dir DIR]\n");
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
        md += format("Made %s by `figures` at algvor `%s`; eps %g, max box %g, domain [%g, %g] x "
                     "[%g, %g].\n\n",
                     m.date.c_str(), m.revision.c_str(), st.eps, st.max_box, st.domain[0],
                     st.domain[1], st.domain[2], st.domain[3]);
        for (const char* key : {"fig1", "fig5", "apollonius", "ellipses"}) {
            const json& f = figs.at(key);
            const std::string type = f.at("type").get<std::string>();
            const long n = f.at("n").get<long>();
            const auto seed = f.at("seed").get<std::uint64_t>();
            const std::string what = f.at("what").get<std::string>();
            md += "### " + what + "\n\n";
            std::fprintf(stderr, "figures: %s (%s, n = %ld, seed %llu) ...\n", key, type.c_str(), n,
                         static_cast<unsigned long long>(seed));
            std::string text;
            Scene scene;
            try {
                text = random_scene_json(type, n, seed, st.domain);
                scene = parse_scene(text);
            } catch (const std::exception& e) {
                md += format("**Pending**: `random_scene_json(\"%s\", %ld, %llu, domain)` is "
                             "refused by this build of the library: \"%s\". No picture is "
                             "made until the library accepts the scene.\n\n",
                             type.c_str(), n, static_cast<unsigned long long>(seed), e.what());
                std::fprintf(stderr, "figures: %s pending: %s\n", key, e.what());
                continue;
            }
            if (const std::optional<std::string> no = cli_refusal(text)) {
                md += format("**Pending**: the scene is drawn (`algvor random --type %s --n %ld "
                             "--seed %llu`), but `algvor diagram` refuses it: \"%s\". No picture "
                             "is made until the command line accepts the scene.\n\n",
                             type.c_str(), n, static_cast<unsigned long long>(seed), no->c_str());
                std::fprintf(stderr, "figures: %s pending: %s\n", key, no->c_str());
                continue;
            }
            const std::string scene_file = std::string(key) + "-scene.json";
            write_file_atomically(out + "/" + scene_file, text);
            md +=
                format("Scene: `%s` (`algvor random --type %s --n %ld --seed %llu`).\n\n",
                       scene_file.c_str(), type.c_str(), n, static_cast<unsigned long long>(seed));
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
                md += format("![%s](%s.png)\n\n`%s.svg` (%s mode): %s.\n\n", file.c_str(),
                             file.c_str(), file.c_str(), paper_mode ? "`--paper`" : "default",
                             stats_line(d).c_str());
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
