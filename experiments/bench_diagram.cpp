// bench_diagram: timings of whole diagrams on random point scenes, beside the paper's Table 1
// and beside CGAL.
//
//   bench_diagram [--quick] [--huge] [--csv FILE] [--no-cgal]
//
// (a) Table 1 (Euclidean row): random `point` scenes in [-2, 2]^2, eps 0.001, max_box 0.05,
//     n = 50, 100, 200, 400, 800; three seeds each, three runs each (the median is kept),
//     in `--paper` mode (the paper's Algorithms 1-2 as published) and in the default mode;
//     time and graph_boxes (the paper's "boxes") beside the paper's figures, with ratios.
// (b) Scaling, default mode, one thread: n = 800, 10^4, 10^5 (and 10^6 with --huge). Each n
//     runs in a fresh process (this program re-executed with --child), which reports its own
//     peak resident set (VmHWM of /proc/self/status, read after the computation: a fresh
//     exec starts a new address space, so nothing of the parent's is counted) and its
//     resident set before the computation (the scene alone). The time is that of the first
//     (cold) run; for n <= 20000 a second (warm) run follows. The log-log slope of the cold
//     time against n is fitted by least squares. With --huge, 10^6 is skipped when the peak
//     extrapolated from the last n (linear in n) would not fit in MemAvailable.
// (c) CGAL's Delaunay triangulation (Exact_predicates_inexact_constructions_kernel: exact
//     predicates, so an exact triangulation) with every Voronoi cell clipped to the domain
//     (half-planes of the Delaunay neighbours, in doubles), timed in the same process on the
//     same scenes: the baseline of the ratio algvor / CGAL.
// --quick: n = 50, 100, 200 with one seed and one run for (a), n = 800 and 10^4 for (b); it
// finishes in well under a minute. Output: Markdown on standard output, and CSV rows (one
// per measured scene) to FILE with --csv.
#include "src/diagram/compute.hpp"
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"

#if ALGVOR_BENCH_CGAL
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr std::array<double, 4> domain{-2, 2, -2, 2};

algvor::Scene point_scene(long n, std::uint64_t seed) {
    return algvor::parse_scene(algvor::random_scene_json("point", n, seed, domain));
}

algvor::DiagramOptions options(bool paper) {
    algvor::DiagramOptions o;
    o.eps = 0.001;
    o.max_box = 0.05;
    o.paper = paper;
    o.threads = 1;
    return o;
}

struct Run {
    double time = 0; ///< wall-clock seconds of compute_diagram (median over runs)
    long boxes = 0, leaves = 0, graph_boxes = 0, unresolved = 0;
    double area = 0;
};

Run run_algvor(const algvor::Scene& s, bool paper, int repeats) {
    std::vector<double> times;
    Run r;
    for (int k = 0; k < repeats; ++k) {
        const auto t0 = Clock::now();
        const algvor::Diagram d = algvor::compute_diagram(s, options(paper));
        times.push_back(seconds(t0));
        r.boxes = d.stats.boxes;
        r.leaves = d.stats.leaves;
        r.graph_boxes = d.stats.graph_boxes;
        r.unresolved = d.stats.unresolved;
        r.area = 0;
        for (const algvor::Cell& c : d.cells)
            r.area += c.area;
    }
    std::sort(times.begin(), times.end());
    r.time = times[times.size() / 2];
    return r;
}

#if ALGVOR_BENCH_CGAL
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Delaunay = CGAL::Delaunay_triangulation_2<K>;

struct CgalRun {
    double time = 0; ///< triangulation + clipped cells
    double area = 0; ///< sum of the clipped cells' areas (a check: the domain's)
};

// Delaunay triangulation of the sites, then each site's Voronoi cell as the domain cut by
// the bisector half-planes of its Delaunay neighbours.
CgalRun run_cgal(const algvor::Scene& s, int repeats) {
    std::vector<K::Point_2> pts;
    pts.reserve(s.sites.size());
    for (const algvor::Site& site : s.sites)
        pts.emplace_back((*site.location)[0], (*site.location)[1]);
    std::vector<double> times;
    CgalRun r;
    for (int k = 0; k < repeats; ++k) {
        const auto t0 = Clock::now();
        Delaunay dt(pts.begin(), pts.end());
        double total = 0;
        std::vector<std::array<double, 2>> poly, out;
        for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
            const double px = v->point().x(), py = v->point().y();
            poly = {{domain[0], domain[2]},
                    {domain[1], domain[2]},
                    {domain[1], domain[3]},
                    {domain[0], domain[3]}};
            auto c = dt.incident_vertices(v), end = c;
            do {
                if (dt.is_infinite(c))
                    continue;
                const double qx = c->point().x(), qy = c->point().y();
                const double ax = qx - px, ay = qy - py;
                const double b = 0.5 * (qx * qx + qy * qy - px * px - py * py);
                out.clear();
                for (std::size_t i = 0; i < poly.size(); ++i) {
                    const auto& u = poly[i];
                    const auto& w = poly[(i + 1) % poly.size()];
                    const double su = ax * u[0] + ay * u[1] - b, sw = ax * w[0] + ay * w[1] - b;
                    if (su <= 0)
                        out.push_back(u);
                    if ((su < 0 && sw > 0) || (su > 0 && sw < 0)) {
                        const double t = su / (su - sw);
                        out.push_back({u[0] + t * (w[0] - u[0]), u[1] + t * (w[1] - u[1])});
                    }
                }
                poly.swap(out);
            } while (++c != end && !poly.empty());
            for (std::size_t i = 0; i < poly.size(); ++i) {
                const auto& u = poly[i];
                const auto& w = poly[(i + 1) % poly.size()];
                total += 0.5 * (u[0] * w[1] - w[0] * u[1]);
            }
        }
        times.push_back(seconds(t0));
        r.area = total;
    }
    std::sort(times.begin(), times.end());
    r.time = times[times.size() / 2];
    return r;
}
#endif

long status_kb(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::size_t len = std::strlen(field);
    while (std::getline(in, line))
        if (line.compare(0, len, field) == 0)
            return std::atol(line.c_str() + len + 1);
    return -1;
}

long meminfo_kb(const char* field) {
    std::ifstream in("/proc/meminfo");
    std::string line;
    const std::size_t len = std::strlen(field);
    while (std::getline(in, line))
        if (line.compare(0, len, field) == 0)
            return std::atol(line.c_str() + len + 1);
    return -1;
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const std::size_t at = line.find(':');
            return at == std::string::npos ? line : line.substr(at + 2);
        }
    return "unknown";
}

std::string command_output(const std::string& cmd) {
    std::string out;
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
    if (!p)
        return out;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p.get()))
        out += buf;
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r'))
        out.pop_back();
    return out;
}

// Table 1 of the paper, Euclidean row.
struct PaperRow {
    long n;
    double time;
    long boxes;
};
constexpr PaperRow paper_table1[] = {
    {50, 0.87, 2008}, {100, 1.9, 2981}, {200, 3.9, 4210}, {400, 7.5, 5975}, {800, 13.9, 8222}};

// One scaling measurement in this (fresh) process; prints one line for the parent.
int child_main(long n, std::uint64_t seed, bool cgal) {
    const algvor::Scene s = point_scene(n, seed);
    const long rss_scene = status_kb("VmRSS:");
    const Run r = run_algvor(s, false, 1);
    const long hwm = status_kb("VmHWM:");
    // A second, warm run (allocator pools grown, pages mapped) where it is cheap.
    const double warm = n <= 20000 ? run_algvor(s, false, 1).time : -1;
    double cgal_time = -1;
#if ALGVOR_BENCH_CGAL
    if (cgal)
        cgal_time = run_cgal(s, 1).time;
#else
    (void)cgal;
#endif
    std::printf("RESULT %.6f %ld %ld %ld %ld %ld %ld %.17g %.6f %.6f\n", r.time, r.boxes, r.leaves,
                r.graph_boxes, r.unresolved, rss_scene, hwm, r.area, cgal_time, warm);
    return 0;
}

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

} // namespace

int main(int argc, char** argv) {
    bool quick = false, huge = false, cgal = ALGVOR_BENCH_CGAL != 0;
    std::string csv_path;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--quick") {
            quick = true;
        } else if (a == "--huge") {
            huge = true;
        } else if (a == "--no-cgal") {
            cgal = false;
        } else if (a == "--csv" && i + 1 < argc) {
            csv_path = argv[++i];
        } else if (a == "--child" && i + 3 < argc) {
            return child_main(std::atol(argv[i + 1]), std::strtoull(argv[i + 2], nullptr, 10),
                              std::string(argv[i + 3]) == "1");
        } else {
            std::fprintf(stderr,
                         "usage: bench_diagram [--quick] [--huge] [--no-cgal] [--csv FILE]\n");
            return 2;
        }
    }
    std::string csv =
        "part,mode,n,seed,time_s,boxes,leaves,graph_boxes,unresolved,area,peak_rss_kb,scene_rss_kb,"
        "cgal_time_s,paper_time_s,paper_boxes\n";
    auto csv_row = [&](const std::string& part, const std::string& mode, long n, std::uint64_t seed,
                       const Run& r, long peak, long scene_rss, double cgal_t, double ptime,
                       long pboxes) {
        std::ostringstream o;
        o.precision(9);
        o << part << "," << mode << "," << n << "," << seed << "," << r.time << "," << r.boxes
          << "," << r.leaves << "," << r.graph_boxes << "," << r.unresolved << "," << r.area << ","
          << peak << "," << scene_rss << "," << cgal_t << "," << ptime << "," << pboxes << "\n";
        csv += o.str();
    };

    char exe[4096] = {0};
    const ssize_t exe_len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (exe_len <= 0) {
        std::fprintf(stderr, "bench_diagram: cannot read /proc/self/exe\n");
        return 1;
    }

    std::printf("# bench_diagram%s\n\n", quick ? " --quick" : "");
    std::printf("- machine: %s, nproc %u (sysconf %ld)\n", cpu_model().c_str(),
                std::thread::hardware_concurrency(), sysconf(_SC_NPROCESSORS_ONLN));
    std::printf("- compiler: %s %s; flags: %s\n",
#if defined(__clang__)
                "clang",
#else
                "gcc",
#endif
                __VERSION__, ALGVOR_BENCH_FLAGS);
    std::printf("- algvor: %s\n", command_output("git -C '" ALGVOR_SOURCE_DIR
                                                 "' describe --always --dirty 2>/dev/null")
                                      .c_str());
    std::printf("- CGAL baseline: %s\n",
                cgal ? "Delaunay_triangulation_2, Epick, cells clipped to the domain" : "off");
    std::printf("- scenes: random_scene_json(\"point\", n, seed, [-2, 2, -2, 2]), eps 0.001, "
                "max_box 0.05, one thread\n\n");
    std::fflush(stdout);

    // (a) Table 1.
    const std::vector<long> ns_a =
        quick ? std::vector<long>{50, 100, 200} : std::vector<long>{50, 100, 200, 400, 800};
    const int seeds_a = quick ? 1 : 3, runs_a = quick ? 1 : 3;
    std::printf("## (a) Table 1, Euclidean row: paper vs --paper vs default (%d seed(s), median of "
                "%d run(s) "
                "each, mean over seeds)\n\n",
                seeds_a, runs_a);
    std::printf("| n | paper time s | paper boxes | --paper time s | --paper graph_boxes | time "
                "ratio | boxes ratio "
                "| default time s | default graph_boxes | time ratio | boxes ratio | CGAL time s | "
                "default / CGAL |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::fflush(stdout);
    for (long n : ns_a) {
        const PaperRow* pr = nullptr;
        for (const PaperRow& p : paper_table1)
            if (p.n == n)
                pr = &p;
        double tp = 0, td = 0, tc = 0, bp = 0, bd = 0;
        for (int k = 0; k < seeds_a; ++k) {
            const std::uint64_t seed = std::uint64_t(k + 1);
            const algvor::Scene s = point_scene(n, seed);
            const Run p = run_algvor(s, true, runs_a);
            const Run d = run_algvor(s, false, runs_a);
            double c = -1;
#if ALGVOR_BENCH_CGAL
            if (cgal)
                c = run_cgal(s, runs_a).time;
#endif
            tp += p.time / seeds_a;
            td += d.time / seeds_a;
            tc += c / seeds_a;
            bp += double(p.graph_boxes) / seeds_a;
            bd += double(d.graph_boxes) / seeds_a;
            csv_row("a", "paper", n, seed, p, -1, -1, c, pr ? pr->time : -1, pr ? pr->boxes : -1);
            csv_row("a", "default", n, seed, d, -1, -1, c, pr ? pr->time : -1, pr ? pr->boxes : -1);
        }
        std::printf("| %ld | %s | %ld | %s | %.0f | %s | %s | %s | %.0f | %s | %s | %s | %s |\n", n,
                    fmt("%.2f", pr->time).c_str(), pr->boxes, fmt("%.3f", tp).c_str(), bp,
                    fmt("%.3f", tp / pr->time).c_str(), fmt("%.2f", bp / double(pr->boxes)).c_str(),
                    fmt("%.3f", td).c_str(), bd, fmt("%.3f", td / pr->time).c_str(),
                    fmt("%.2f", bd / double(pr->boxes)).c_str(),
                    cgal ? fmt("%.5f", tc).c_str() : "-",
                    cgal ? fmt("%.0f", td / tc).c_str() : "-");
        std::fflush(stdout);
    }

    // (b) Scaling, each n in a fresh process.
    std::vector<long> ns_b =
        quick ? std::vector<long>{800, 10000} : std::vector<long>{800, 10000, 100000};
    if (huge)
        ns_b.push_back(1000000);
    std::printf(
        "\n## (b) Scaling, default mode, one thread (each n in a fresh process; seed 1)\n\n");
    std::printf("| n | time s (cold) | time s (warm) | boxes | leaves | graph_boxes | unresolved | "
                "peak RSS MB | scene-only RSS MB "
                "| CGAL time s | algvor / CGAL |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::fflush(stdout);
    std::vector<double> lx, ly;
    double kb_per_site = 0;
    for (long n : ns_b) {
        if (n >= 1000000 && kb_per_site > 0) {
            // Refuse a run that would not fit: the peak grows linearly with n.
            const double need = kb_per_site * double(n),
                         avail = double(meminfo_kb("MemAvailable:"));
            if (avail > 0 && need > 0.9 * avail) {
                std::printf("| %ld | skipped: needs about %.1f GB (%.1f KB a site at the last n), "
                            "MemAvailable %.1f GB |\n",
                            n, need / 1048576, kb_per_site, avail / 1048576);
                continue;
            }
        }
        const std::string cmd = "'" + std::string(exe, std::size_t(exe_len)) + "' --child " +
                                std::to_string(n) + " 1 " + (cgal ? "1" : "0");
        const std::string out = command_output(cmd);
        const std::size_t at = out.find("RESULT ");
        if (at == std::string::npos) {
            std::printf("| %ld | child failed: %s |\n", n, out.c_str());
            continue;
        }
        Run r;
        long rss_scene = 0, hwm = 0;
        double cgal_t = -1;
        std::istringstream in(out.substr(at + 7));
        double warm = -1;
        in >> r.time >> r.boxes >> r.leaves >> r.graph_boxes >> r.unresolved >> rss_scene >> hwm >>
            r.area >> cgal_t >> warm;
        csv_row("b", "default", n, 1, r, hwm, rss_scene, cgal_t, -1, -1);
        if (warm > 0) {
            Run w = r;
            w.time = warm;
            csv_row("b", "default-warm", n, 1, w, hwm, rss_scene, cgal_t, -1, -1);
        }
        kb_per_site = double(hwm) / double(n);
        lx.push_back(std::log(double(n)));
        ly.push_back(std::log(r.time));
        std::printf("| %ld | %s | %s | %ld | %ld | %ld | %ld | %s | %s | %s | %s |\n", n,
                    fmt("%.3f", r.time).c_str(), warm > 0 ? fmt("%.3f", warm).c_str() : "-",
                    r.boxes, r.leaves, r.graph_boxes, r.unresolved,
                    fmt("%.1f", double(hwm) / 1024).c_str(),
                    fmt("%.1f", double(rss_scene) / 1024).c_str(),
                    cgal_t >= 0 ? fmt("%.4f", cgal_t).c_str() : "-",
                    cgal_t > 0 ? fmt("%.0f", r.time / cgal_t).c_str() : "-");
        std::fflush(stdout);
    }
    if (lx.size() >= 2) {
        double mx = 0, my = 0;
        for (std::size_t k = 0; k < lx.size(); ++k)
            mx += lx[k] / double(lx.size()), my += ly[k] / double(lx.size());
        double sxy = 0, sxx = 0;
        for (std::size_t k = 0; k < lx.size(); ++k)
            sxy += (lx[k] - mx) * (ly[k] - my), sxx += (lx[k] - mx) * (lx[k] - mx);
        std::printf(
            "\nlog-log slope of the cold time against n (least squares over %zu points): %.3f\n",
            lx.size(), sxy / sxx);
    }
    if (!csv_path.empty()) {
        std::ofstream f(csv_path);
        f << csv;
        if (!f) {
            std::fprintf(stderr, "bench_diagram: cannot write %s\n", csv_path.c_str());
            return 1;
        }
        std::printf("\nCSV: %s\n", csv_path.c_str());
    }
    return 0;
}
