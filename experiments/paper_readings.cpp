// paper_readings: which reading of the paper's Algorithms 1-2 gives its Table 1 "boxes".
//
//   paper_readings [--types T,T..] [--n N,N..] [--seeds K] [--check] [--paper-dir DIR]
//                  [--sites-domain XMIN,XMAX,YMIN,YMAX]
//
// An independent re-run of the subdivision phase (it shares no code with src/subdivision):
// closed-form tensor Bernstein patches of point, anisotropic and l_p fields on each box (the
// coefficients of (x - a)^p over [lo, hi] are (lo - a)^(p - i) (hi - a)^i; the cross term of
// an anisotropic field is the product of the two degree-2 patches of x - a and y - b), in
// doubles: statistics only, nothing here is certified. Each reading changes one thing against
// `literal`, which is what `algvor diagram --paper` runs:
//   literal  Algorithm 1 with Algorithm 2 (U = min maxcoef, drop mincoef >= U; the field
//            attaining U kept), depth-first, split at the midpoint of the longest side (x on
//            ties); stop at one field, at <= 3 fields with no side above max_box, or at
//            longest side <= eps
//   exact    Algorithm 2 on the exact range of each field over the box, not its Bernstein
//            min/max coefficients (the best any bound of one field can do)
//   lifted   point sites only: every field minus x^2 + y^2 (affine: its Bernstein bounds are
//            its corner values, exact)
//   stop2    stop at <= 2 fields instead of 3
//   area     "|D| < eps" read as the area of D (on [-2, 2]^2 the same as stopping every box at
//            the max-box size, side 0.03125: 0.03125^2 < 0.001 < 0.0625 x 0.03125)
//   ytie     square boxes split in y first (x first otherwise)
//   maxall   one-field boxes split for max_box too ("all boxes are subdivided until their
//            longest side is at most 0.05")
//   nomax    no max_box: a box of <= 3 fields stops at any size
//   pair4    Algorithm 2, then Section 2.2's fact ("if the control grids of two fields do not
//            intersect, the upper one does not contribute") tested on every pair when at most
//            4 fields survive: what the default mode adds
//   pairall  the same pairwise test on every box, whatever the number of survivors
// Counts per reading, each the median over the seeds: graph (leaves with >= 2 fields: the
// graph_boxes that table1 reports), two (leaves with exactly 2), four (with 4 or more),
// leaves, and crossed: the graph leaves that the diagram actually crosses (point sites exactly,
// from the nearest site at the 4 corners, since cells are convex; other types from a 5 x 5
// grid of points, a lower bound). Under `area` the crossed leaves are the cells of the
// max-box grid that the diagram crosses, whatever the filter (every filter keeps every field
// that is least somewhere in the box).
//
// --check also runs compute_diagram in the paper's mode on every scene and fails (exit 1)
// unless its boxes, leaves and graph_boxes are literal's: --paper is then Algorithms 1-2 as
// this program reads them, counted by an independent implementation.
//
// Scenes are table1's: random_scene_json(type, n, seed, domain), seeds 1..K, with domain, eps
// and max_box from papers/emm2013/settings.json (--sites-domain: the sites drawn in another
// box, the subdivision still over the stated domain; no --check then); the paper's boxes from table1.csv. The
// Markdown tables go to standard output. Exit status: 0 done, 2 bad usage, 1 check failed.
#include "experiments/harness.hpp"

#include "src/scene/random.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

using namespace algvor;
using namespace algvor::experiments;
using nlohmann::json;

namespace {

struct Field {
    double a = 0, b = 0;                 ///< the site
    double m11 = 1, m12 = 0, m22 = 1;    ///< anisotropic: (q - p)^T M (q - p)
    int p = 2;                           ///< l_p exponent (2: Euclidean, squared)
    bool anisotropic = false;
};

struct BoxD {
    double x0, x1, y0, y1;
    double size() const { return std::max(x1 - x0, y1 - y0); }
};

enum class Reading { literal, exact, lifted, stop2, area, ytie, maxall, nomax, pair4, pairall };
const std::array<Reading, 10> all_readings = {
    Reading::literal, Reading::exact, Reading::lifted, Reading::stop2, Reading::area,
    Reading::ytie,    Reading::maxall, Reading::nomax, Reading::pair4, Reading::pairall};
const char* name(Reading r) {
    switch (r) {
    case Reading::literal: return "literal";
    case Reading::exact: return "exact";
    case Reading::lifted: return "lifted";
    case Reading::stop2: return "stop2";
    case Reading::area: return "area";
    case Reading::ytie: return "ytie";
    case Reading::maxall: return "maxall";
    case Reading::nomax: return "nomax";
    case Reading::pair4: return "pair4";
    case Reading::pairall: return "pairall";
    }
    return "?";
}

struct Counts {
    long boxes = 0, leaves = 0, graph = 0, two = 0, four = 0, crossed = 0;
};

double value(const Field& f, double x, double y) {
    const double u = x - f.a, v = y - f.b;
    if (f.anisotropic)
        return f.m11 * u * u + 2 * f.m12 * u * v + f.m22 * v * v;
    return std::pow(u, f.p) + std::pow(v, f.p);
}

// The tensor Bernstein coefficients of f over the box, degree (p, p), row-major in x.
void control_grid(const Field& f, const BoxD& d, std::vector<double>& g) {
    const int p = f.p;
    std::array<double, 9> X{}, Y{};
    for (int i = 0; i <= p; ++i) {
        X[std::size_t(i)] = std::pow(d.x0 - f.a, p - i) * std::pow(d.x1 - f.a, i);
        Y[std::size_t(i)] = std::pow(d.y0 - f.b, p - i) * std::pow(d.y1 - f.b, i);
    }
    const std::array<double, 3> U = {d.x0 - f.a, 0.5 * (d.x0 + d.x1) - f.a, d.x1 - f.a},
                                V = {d.y0 - f.b, 0.5 * (d.y0 + d.y1) - f.b, d.y1 - f.b};
    g.resize(std::size_t((p + 1) * (p + 1)));
    for (std::size_t i = 0; i <= std::size_t(p); ++i)
        for (std::size_t j = 0; j <= std::size_t(p); ++j)
            g[i * std::size_t(p + 1) + j] =
                f.anisotropic ? f.m11 * X[i] + 2 * f.m12 * U[i] * V[j] + f.m22 * Y[j]
                              : X[i] + Y[j];
}

// The bounds that Algorithm 2 reads, under the reading.
void bounds(const Field& f, const BoxD& d, Reading r, std::vector<double>& scratch, double& lo,
            double& hi) {
    if (r == Reading::lifted && !f.anisotropic && f.p == 2) {
        lo = INFINITY, hi = -INFINITY;
        for (double x : {d.x0, d.x1})
            for (double y : {d.y0, d.y1}) {
                const double v = -2 * f.a * x - 2 * f.b * y + f.a * f.a + f.b * f.b;
                lo = std::min(lo, v), hi = std::max(hi, v);
            }
        return;
    }
    if (r == Reading::exact) {
        // A convex field: the maximum at a corner; the minimum at the site when it is in the
        // box, else on a side (each side's minimiser of a convex quadratic, or the l_p sum's).
        hi = -INFINITY;
        for (double x : {d.x0, d.x1})
            for (double y : {d.y0, d.y1})
                hi = std::max(hi, value(f, x, y));
        if (f.a >= d.x0 && f.a <= d.x1 && f.b >= d.y0 && f.b <= d.y1) {
            lo = 0;
            return;
        }
        if (!f.anisotropic) { // separable
            auto least = [&](double l, double h, double a) {
                return a >= l && a <= h ? 0.0 : std::min(std::pow(l - a, f.p), std::pow(h - a, f.p));
            };
            lo = least(d.x0, d.x1, f.a) + least(d.y0, d.y1, f.b);
            return;
        }
        lo = INFINITY;
        for (double x : {d.x0, d.x1})
            lo = std::min(lo, value(f, x, std::clamp(f.b - f.m12 * (x - f.a) / f.m22, d.y0, d.y1)));
        for (double y : {d.y0, d.y1})
            lo = std::min(lo, value(f, std::clamp(f.a - f.m12 * (y - f.b) / f.m11, d.x0, d.x1), y));
        return;
    }
    control_grid(f, d, scratch);
    lo = *std::min_element(scratch.begin(), scratch.end());
    hi = *std::max_element(scratch.begin(), scratch.end());
}

Counts subdivide(const std::vector<Field>& fields, const std::array<double, 4>& domain, double eps,
                 double max_box, Reading r) {
    struct Item {
        BoxD box;
        std::vector<int> f;
    };
    Counts c;
    std::vector<Item> stack;
    stack.push_back({{domain[0], domain[1], domain[2], domain[3]}, {}});
    for (int i = 0; i < int(fields.size()); ++i)
        stack.back().f.push_back(i);
    c.boxes = 1;
    std::vector<double> lo, hi, scratch;
    std::vector<std::vector<double>> grids;
    const std::size_t pair_limit =
        r == Reading::pair4 ? 4 : r == Reading::pairall ? fields.size() : 0;
    const std::size_t stop_at = r == Reading::stop2 ? 2 : 3;
    while (!stack.empty()) {
        Item it = std::move(stack.back());
        stack.pop_back();
        const BoxD& d = it.box;
        // Algorithm 2.
        const std::size_t m = it.f.size();
        lo.resize(m), hi.resize(m);
        double U = INFINITY;
        std::size_t best = 0;
        for (std::size_t k = 0; k < m; ++k) {
            bounds(fields[std::size_t(it.f[k])], d, r, scratch, lo[k], hi[k]);
            if (hi[k] < U)
                U = hi[k], best = k;
        }
        std::vector<int> kept;
        for (std::size_t k = 0; k < m; ++k)
            if (k == best || lo[k] < U)
                kept.push_back(it.f[k]);
        // Section 2.2's pairwise test: a field whose control grid lies above another's.
        if (kept.size() > 1 && kept.size() <= pair_limit) {
            grids.resize(kept.size());
            for (std::size_t k = 0; k < kept.size(); ++k)
                control_grid(fields[std::size_t(kept[k])], d, grids[k]);
            std::vector<char> dead(kept.size(), 0);
            for (std::size_t i = 0; i < kept.size(); ++i)
                for (std::size_t j = 0; j < kept.size() && !dead[i]; ++j) {
                    if (i == j || dead[j] || grids[i].size() != grids[j].size())
                        continue;
                    bool above = true;
                    for (std::size_t k = 0; k < grids[i].size() && above; ++k)
                        above = grids[i][k] > grids[j][k];
                    dead[i] = above;
                }
            std::vector<int> alive;
            for (std::size_t k = 0; k < kept.size(); ++k)
                if (!dead[k])
                    alive.push_back(kept[k]);
            kept.swap(alive);
        }
        it.f.swap(kept);
        const std::size_t count = it.f.size();
        const bool at_eps = r == Reading::area ? (d.x1 - d.x0) * (d.y1 - d.y0) < eps
                                               : d.size() <= eps;
        const double most = r == Reading::nomax ? INFINITY : max_box;
        const bool stop = (count == 1 && (r != Reading::maxall || d.size() <= max_box)) ||
                          at_eps || (count <= stop_at && d.size() <= most);
        if (stop) {
            ++c.leaves;
            if (count < 2)
                continue;
            ++c.graph;
            c.two += count == 2;
            c.four += count >= 4;
            // Crossed: the nearest of the box's fields (every field least somewhere in the box
            // survived the filter) is not the same at every sample point.
            const bool convex_cells = !fields[std::size_t(it.f[0])].anisotropic &&
                                      fields[std::size_t(it.f[0])].p == 2;
            const int steps = convex_cells ? 1 : 4;
            int first = -1;
            bool crossed = false;
            for (int gx = 0; gx <= steps && !crossed; ++gx)
                for (int gy = 0; gy <= steps && !crossed; ++gy) {
                    const double x = d.x0 + (d.x1 - d.x0) * gx / steps,
                                 y = d.y0 + (d.y1 - d.y0) * gy / steps;
                    int nearest = -1;
                    double least = INFINITY;
                    for (int f : it.f) {
                        const double v = value(fields[std::size_t(f)], x, y);
                        if (v < least)
                            least = v, nearest = f;
                    }
                    if (first < 0)
                        first = nearest;
                    else
                        crossed = nearest != first;
                }
            c.crossed += crossed;
            continue;
        }
        Item a = it, b = it;
        if (r == Reading::ytie ? d.x1 - d.x0 > d.y1 - d.y0 : d.x1 - d.x0 >= d.y1 - d.y0)
            a.box.x1 = b.box.x0 = 0.5 * (d.x0 + d.x1);
        else
            a.box.y1 = b.box.y0 = 0.5 * (d.y0 + d.y1);
        c.boxes += 2;
        stack.push_back(std::move(a));
        stack.push_back(std::move(b));
    }
    return c;
}

std::vector<Field> fields_of(const std::string& scene_json) {
    std::vector<Field> out;
    const json scene = json::parse(scene_json);
    for (const json& s : scene.at("sites")) {
        Field f;
        f.a = s.at("p")[0].get<double>();
        f.b = s.at("p")[1].get<double>();
        const std::string type = s.at("type").get<std::string>();
        if (type == "anisotropic") {
            f.anisotropic = true;
            f.m11 = s.at("M")[0][0].get<double>();
            f.m12 = s.at("M")[0][1].get<double>();
            f.m22 = s.at("M")[1][1].get<double>();
        } else if (type == "lp") {
            f.p = s.at("exponent").get<int>();
        } else if (type != "point") {
            throw std::runtime_error("paper_readings: unsupported site type " + type);
        }
        out.push_back(f);
    }
    return out;
}

long median(std::vector<long> v) {
    std::sort(v.begin(), v.end());
    const std::size_t k = v.size() / 2;
    return v.size() % 2 ? v[k] : (v[k - 1] + v[k]) / 2;
}

} // namespace

int main(int argc, char** argv) {
    std::vector<std::string> types = {"point", "anisotropic", "lp4", "lp8"};
    std::vector<long> ns = {50, 100, 200, 400, 800};
    int seeds = 3;
    bool check = false;
    std::string pdir = paper_dir();
    std::optional<std::array<double, 4>> sites_domain;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        auto next = [&]() -> std::string {
            if (k + 1 >= argc) {
                std::fprintf(stderr, "paper_readings: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++k];
        };
        if (a == "--types")
            types = comma_list(next());
        else if (a == "--n") {
            ns.clear();
            for (const std::string& s : comma_list(next()))
                ns.push_back(std::stol(s));
        } else if (a == "--seeds")
            seeds = std::stoi(next());
        else if (a == "--check")
            check = true;
        else if (a == "--paper-dir")
            pdir = next();
        else if (a == "--sites-domain") {
            const std::vector<std::string> v = comma_list(next());
            if (v.size() != 4) {
                std::fprintf(stderr, "paper_readings: --sites-domain needs 4 numbers\n");
                return 2;
            }
            sites_domain = std::array<double, 4>{std::stod(v[0]), std::stod(v[1]),
                                                 std::stod(v[2]), std::stod(v[3])};
        }
        else {
            std::fprintf(stderr, "usage: paper_readings [--types T,T..] [--n N,N..] [--seeds K] "
                                 "[--check] [--paper-dir DIR] [--sites-domain XMIN,XMAX,YMIN,YMAX]\n");
            return 2;
        }
    }
    const json settings = read_settings(pdir + "/settings.json");
    const json& stated = settings.at("stated");
    const std::array<double, 4> domain = stated.at("domain").get<std::array<double, 4>>();
    const double eps = stated.at("eps").get<double>(), max_box = stated.at("max_box").get<double>();
    const std::vector<PaperRow> paper = read_paper_table(pdir + "/table1.csv");
    if (sites_domain && check) {
        std::fprintf(stderr, "paper_readings: --check needs the stated domain\n");
        return 2;
    }

    // (type, n, reading) -> counts per seed
    std::map<std::tuple<std::string, long, Reading>, std::vector<Counts>> got;
    int failures = 0;
    for (const std::string& type : types)
        for (long n : ns)
            for (int s = 1; s <= seeds; ++s) {
                std::fprintf(stderr, "paper_readings: %s n = %ld seed %d\n", type.c_str(), n, s);
                const std::string text = random_scene_json(type, n, std::uint64_t(s), sites_domain.value_or(domain));
                const std::vector<Field> fields = fields_of(text);
                for (Reading r : all_readings) {
                    if (r == Reading::lifted && type != "point")
                        continue;
                    got[{type, n, r}].push_back(subdivide(fields, domain, eps, max_box, r));
                }
                if (check) {
                    const Run run = run_diagram(parse_scene(text),
                                                table1_options(eps, max_box, true), 1);
                    const Counts& c = got[{type, n, Reading::literal}].back();
                    if (run.stats.boxes != c.boxes || run.stats.leaves != c.leaves ||
                        run.stats.graph_boxes != c.graph) {
                        ++failures;
                        std::fprintf(stderr,
                                     "paper_readings: %s n = %ld seed %d: --paper boxes %ld "
                                     "leaves %ld graph_boxes %ld, literal %ld %ld %ld\n",
                                     type.c_str(), n, s, run.stats.boxes, run.stats.leaves,
                                     run.stats.graph_boxes, c.boxes, c.leaves, c.graph);
                    }
                }
            }

    auto cell = [&](const std::string& type, long n, Reading r, long Counts::*what) {
        const auto it = got.find({type, n, r});
        if (it == got.end())
            return std::string("-");
        std::vector<long> v;
        for (const Counts& c : it->second)
            v.push_back(c.*what);
        const long m = median(v);
        const PaperRow* p = find_paper_row(paper, type, n);
        char buf[64];
        if (p && p->boxes > 0)
            std::snprintf(buf, sizeof buf, "%ld (%.2f)", m, double(m) / double(p->boxes));
        else
            std::snprintf(buf, sizeof buf, "%ld", m);
        return std::string(buf);
    };
    auto table = [&](const char* title, long Counts::*what, const std::vector<Reading>& rs) {
        std::printf("\n%s (median over %d seed%s; in brackets: / the paper's boxes)\n\n| diagram "
                    "| n | paper |",
                    title, seeds, seeds == 1 ? "" : "s");
        for (Reading r : rs)
            std::printf(" %s |", name(r));
        std::printf("\n|---|---|---|");
        for (std::size_t k = 0; k < rs.size(); ++k)
            std::printf("---|");
        std::printf("\n");
        for (const std::string& type : types)
            for (long n : ns) {
                const PaperRow* p = find_paper_row(paper, type, n);
                std::printf("| %s | %ld | %ld |", p ? p->diagram.c_str() : type.c_str(), n,
                            p ? p->boxes : 0L);
                for (Reading r : rs)
                    std::printf(" %s |", cell(type, n, r, what).c_str());
                std::printf("\n");
            }
    };
    const std::vector<Reading> every(all_readings.begin(), all_readings.end());
    table("Leaves with two or more fields (graph_boxes)", &Counts::graph, every);
    table("Leaves that the diagram crosses", &Counts::crossed, every);
    table("Leaves with exactly two fields", &Counts::two, every);
    table("Leaves with four or more fields (they stopped at eps; under `area`, at the max-box "
          "size)",
          &Counts::four, every);
    table("Leaves", &Counts::leaves, every);
    if (check)
        std::printf("\n--check: %s\n", failures ? "FAILED (see standard error)"
                                                : "--paper's boxes, leaves and graph_boxes are "
                                                  "literal's on every scene");
    return failures ? 1 : 0;
}
