// bench_diagram: beyond the paper. Scaling of whole diagrams to 10^6 sites, and the same
// scenes beside CGAL, as ratios.
//
//   bench_diagram [--quick] [--out DIR] [--limit S] [--memory-gb G] [--no-cgal]
//
// (a) Scaling, default mode, one thread: `point` and `anisotropic` scenes
//     (random_scene_json(type, n, 1, [-2, 2]^2), eps 0.001, max_box 0.05) for n = 10^3, 10^4,
//     10^5, 10^6 (quick: 10^3 and 10^4 for point, 10^3 for anisotropic). Each n runs in a
//     fresh process (this program re-executed with --child, which makes the scene itself), so
//     its peak resident set (VmHWM, read after the computation) counts nothing of the
//     parent's; it also reports its resident set with the scene alone. The time is that of the
//     first (cold) run; for n <= 20000 a second (warm) run follows. The child runs under a
//     wall-clock limit (S, default 600 s; killed past it) and an address-space limit
//     (RLIMIT_AS, 2.5 G GB, G default 8: reserved pages that are never touched count there,
//     see child_main). Before a run, the peak memory (resident) and time are extrapolated
//     from the largest n measured so far (memory linear in n; time with the log-log slope
//     measured so far, at least 1); an n whose extrapolation exceeds a limit is not run, and
//     the table says so with the numbers it was judged on. The log-log slope of the cold time
//     against n is fitted by least squares.
// (b) CGAL, in the same child process and on the same scene, right after algvor:
//     - point: Delaunay_triangulation_2 (Epick: exact predicates) with every Voronoi cell
//       clipped to the domain (half-planes of the Delaunay neighbours, in doubles);
//     - power: Regular_triangulation_2 (Epick) with every power cell clipped likewise
//       (n = 10^3, 10^4, 10^5; quick: 10^3);
//     - circle: Apollonius_graph_2 (the graph only: its cells are bounded by hyperbolic arcs),
//       run when `algvor diagram` accepts circle scenes (cli_refusal), and reported as pending,
//       with the refusal, until then.
//     The sum of the clipped cells' areas is a check (the domain's area, 16).
// Outputs in DIR (default out/scaling): scaling.csv (one row per run, with the machine),
// scaling.json, scaling.md. A progress line per run goes to standard error.
#include "experiments/harness.hpp"

#include "src/io/files.hpp"
#include "src/scene/random.hpp"

#if ALGVOR_BENCH_CGAL
#include <CGAL/Apollonius_graph_2.h>
#include <CGAL/Apollonius_graph_traits_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>

using namespace algvor;
using namespace algvor::experiments;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr std::array<double, 4> domain{-2, 2, -2, 2};

// A site for the CGAL baselines, read from the scene's JSON text (independent of the
// library's parser): location, and the weight w (power) or radius r (circle).
struct Weighted {
    double x = 0, y = 0, w = 0;
};

std::vector<Weighted> weighted_sites(const std::string& text) {
    const json j = json::parse(text);
    std::vector<Weighted> out;
    for (const json& s : j.at("sites")) {
        Weighted w;
        const json& p = s.contains("p") ? s.at("p") : s.at("c");
        w.x = p.at(0).get<double>();
        w.y = p.at(1).get<double>();
        if (s.contains("w"))
            w.w = s.at("w").get<double>();
        if (s.contains("r"))
            w.w = s.at("r").get<double>();
        out.push_back(w);
    }
    return out;
}

// The domain cut by the half-planes a.x <= b, one per neighbour; returns the area.
struct Clipper {
    std::vector<std::array<double, 2>> poly, out;
    void reset() {
        poly = {{domain[0], domain[2]},
                {domain[1], domain[2]},
                {domain[1], domain[3]},
                {domain[0], domain[3]}};
    }
    void cut(double ax, double ay, double b) {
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
    }
    double area() const {
        double a = 0;
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const auto& u = poly[i];
            const auto& w = poly[(i + 1) % poly.size()];
            a += 0.5 * (u[0] * w[1] - w[0] * u[1]);
        }
        return a;
    }
};

struct CgalRun {
    double time = -1; ///< seconds; -1 when not run
    double area = -1; ///< sum of the clipped cells (the domain's area), -1 for the graph only
    std::string what = "none";
};

#if ALGVOR_BENCH_CGAL
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Delaunay triangulation, then each site's cell as the domain cut by the bisectors of its
// Delaunay neighbours.
CgalRun cgal_delaunay(const std::vector<Weighted>& sites) {
    using Delaunay = CGAL::Delaunay_triangulation_2<K>;
    std::vector<K::Point_2> pts;
    for (const Weighted& s : sites)
        pts.emplace_back(s.x, s.y);
    CgalRun r;
    r.what = "Delaunay_triangulation_2 + clipped cells";
    const auto t0 = Clock::now();
    Delaunay dt(pts.begin(), pts.end());
    double total = 0;
    Clipper c;
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
        const double px = v->point().x(), py = v->point().y();
        c.reset();
        auto q = dt.incident_vertices(v), end = q;
        do {
            if (dt.is_infinite(q))
                continue;
            const double qx = q->point().x(), qy = q->point().y();
            c.cut(qx - px, qy - py, 0.5 * (qx * qx + qy * qy - px * px - py * py));
        } while (++q != end && !c.poly.empty());
        total += c.area();
    }
    r.time = seconds(t0);
    r.area = total;
    return r;
}

// Regular triangulation of the weighted points (p, w^2), then each non-hidden site's power
// cell: |x - p|^2 - W_p <= |x - q|^2 - W_q for its neighbours q.
CgalRun cgal_regular(const std::vector<Weighted>& sites) {
    using Regular = CGAL::Regular_triangulation_2<K>;
    std::vector<K::Weighted_point_2> pts;
    for (const Weighted& s : sites)
        pts.emplace_back(K::Point_2(s.x, s.y), s.w * s.w);
    CgalRun r;
    r.what = "Regular_triangulation_2 + clipped power cells";
    const auto t0 = Clock::now();
    Regular rt(pts.begin(), pts.end());
    double total = 0;
    Clipper c;
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
        const double px = v->point().x(), py = v->point().y(), wp = v->point().weight();
        c.reset();
        auto q = rt.incident_vertices(v), end = q;
        do {
            if (rt.is_infinite(q))
                continue;
            const double qx = q->point().x(), qy = q->point().y(), wq = q->point().weight();
            c.cut(qx - px, qy - py, 0.5 * (qx * qx + qy * qy - px * px - py * py - wq + wp));
        } while (++q != end && !c.poly.empty());
        total += c.area();
    }
    r.time = seconds(t0);
    r.area = total;
    return r;
}

CgalRun cgal_apollonius(const std::vector<Weighted>& sites) {
    using Traits = CGAL::Apollonius_graph_traits_2<K>;
    using AG = CGAL::Apollonius_graph_2<Traits>;
    CgalRun r;
    r.what = "Apollonius_graph_2 (graph only)";
    const auto t0 = Clock::now();
    AG ag;
    for (const Weighted& s : sites)
        ag.insert(AG::Site_2(K::Point_2(s.x, s.y), s.w));
    r.time = seconds(t0);
    r.area = -1;
    return r;
}
#endif

CgalRun run_cgal(const std::string& type, const std::string& text) {
#if ALGVOR_BENCH_CGAL
    const std::vector<Weighted> sites = weighted_sites(text);
    if (type == "point")
        return cgal_delaunay(sites);
    if (type == "power")
        return cgal_regular(sites);
    if (type == "circle")
        return cgal_apollonius(sites);
#else
    (void)type;
    (void)text;
#endif
    return {};
}

DiagramOptions options() {
    DiagramOptions o;
    o.eps = 0.001;
    o.max_box = 0.05;
    o.threads = 1;
    return o;
}

// One measurement in this fresh process; prints one RESULT line for the parent.
int child_main(const std::string& type, long n, bool cgal, double memory_gb) {
    // The limit is on the address space, which runs ahead of the resident set that the
    // parent's extrapolation and G are about: a vector reserves up to twice what it fills
    // (the leaves' vector, copied as it grows, has both blocks mapped then) and those pages
    // are never touched. Random anisotropic n = 10^5: VmPeak 1.94 GB at VmHWM 1.56 GB on
    // glibc's malloc; under an address-space limit equal to G the 10^6 run that fits in G
    // would have been stopped. jemalloc (src/cli/allocator.cpp) keeps the address space of
    // freed blocks mapped for reuse: VmPeak 2.80 GB at VmHWM 1.51 GB on the same scene,
    // 1.23 GB at 0.56 GB for random point n = 10^5; hence 2.5 G.
    const rlim_t bytes = rlim_t(2.5 * memory_gb * 1073741824.0);
    const rlimit lim{bytes, bytes};
    setrlimit(RLIMIT_AS, &lim);
    try {
        std::string text = random_scene_json(type, n, 1, domain);
        const Scene s = parse_scene(text);
        // Only CGAL reads the text again, and only for the types it has a diagram of.
        const bool cgal_reads = cgal && (type == "point" || type == "power" || type == "circle");
        if (!cgal_reads)
            text = std::string(); // 170 MB at 10^6 sites
        const long rss_scene = rss_kb();
        const Run r = run_diagram(s, options(), 1);
        long hwm = 0;
        {
            std::FILE* f = std::fopen("/proc/self/status", "r");
            char line[256];
            while (f && std::fgets(line, sizeof line, f))
                if (std::strncmp(line, "VmHWM:", 6) == 0)
                    hwm = std::atol(line + 6);
            if (f)
                std::fclose(f);
        }
        // A second, warm run (allocator pools grown, pages mapped) where it is cheap.
        const double warm = n <= 20000 ? run_diagram(s, options(), 1).median() : -1;
        const CgalRun c = cgal_reads ? run_cgal(type, text) : CgalRun{};
        std::printf("RESULT %.6f %ld %ld %ld %ld %d %ld %ld %.17g %.6f %.6f %.17g\n", r.median(),
                    r.stats.boxes, r.stats.leaves, r.stats.graph_boxes, r.stats.unresolved,
                    r.stats.max_depth, rss_scene, hwm, r.area, c.time, warm, c.area);
    } catch (const std::bad_alloc&) {
        std::printf("OOM\n");
        return 3;
    } catch (const std::exception& e) {
        std::printf("ERR %s\n", e.what());
        return 4;
    }
    return 0;
}

struct Measure {
    std::string part, type, status = "ok", cgal_what;
    long n = 0;
    bool ok = false;
    double time = 0, warm = -1, area = 0, cgal_time = -1, cgal_area = -1, wall = 0;
    long boxes = 0, leaves = 0, graph_boxes = 0, unresolved = 0, rss_scene = 0, hwm = 0;
    int max_depth = 0;
};

std::string cgal_name(const std::string& type) {
    return type == "point"    ? "Delaunay_triangulation_2 + clipped cells"
           : type == "power"  ? "Regular_triangulation_2 + clipped power cells"
           : type == "circle" ? "Apollonius_graph_2 (graph only)"
                              : "none";
}

} // namespace

int main(int argc, char** argv) {
    bool quick = false, cgal = ALGVOR_BENCH_CGAL != 0;
    double limit = 600, memory_gb = 8;
    std::string out = "out/scaling";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has = i + 1 < argc;
        if (a == "--quick") {
            quick = true;
        } else if (a == "--no-cgal") {
            cgal = false;
        } else if (a == "--out" && has) {
            out = argv[++i];
        } else if (a == "--limit" && has) {
            limit = std::atof(argv[++i]);
        } else if (a == "--memory-gb" && has) {
            memory_gb = std::atof(argv[++i]);
        } else if (a == "--child" && i + 4 < argc) {
            return child_main(argv[i + 1], std::atol(argv[i + 2]), std::string(argv[i + 3]) == "1",
                              std::atof(argv[i + 4]));
        } else {
            std::fprintf(stderr, "usage: bench_diagram [--quick] [--out DIR] [--limit S] "
                                 "[--memory-gb G] [--no-cgal]\n");
            return 2;
        }
    }
    char exe[4096] = {0};
    const ssize_t exe_len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (exe_len <= 0) {
        std::fprintf(stderr, "bench_diagram: cannot read /proc/self/exe\n");
        return 1;
    }
    elapsed();
    const Machine m = machine();

    struct Series {
        std::string part, type;
        std::vector<long> ns;
    };
    std::vector<Series> series;
    if (quick) {
        series = {{"scaling", "point", {1000, 10000}},
                  {"scaling", "anisotropic", {1000}},
                  {"cgal", "power", {1000}},
                  {"cgal", "circle", {1000}}};
    } else {
        series = {{"scaling", "point", {1000, 10000, 100000, 1000000}},
                  {"scaling", "anisotropic", {1000, 10000, 100000, 1000000}},
                  {"cgal", "power", {1000, 10000, 100000}},
                  {"cgal", "circle", {1000, 10000}}};
    }

    std::vector<Measure> all;
    std::vector<std::pair<std::string, double>> slopes;
    for (const Series& s : series) {
        std::vector<double> xs, ts;
        double kb_per_site = 0, last_n = 0, last_t = 0;
        std::string stop;
        for (long n : s.ns) {
            Measure r;
            r.part = s.part;
            r.type = s.type;
            r.n = n;
            r.cgal_what = cgal ? cgal_name(s.type) : "off";
            if (s.type == "circle") {
                // Timed only where the command line computes circle diagrams (cli_refusal).
                try {
                    if (const auto no = cli_refusal(random_scene_json("circle", 16, 1, domain)))
                        r.status =
                            "pending: `algvor diagram` refuses circle scenes: \"" + *no + "\"";
                } catch (const std::exception& e) {
                    r.status = std::string("pending: the library refuses circle scenes (\"") +
                               e.what() + "\")";
                }
            }
            if (r.status == "ok" && !stop.empty())
                r.status = "not run: " + stop;
            if (r.status == "ok" && last_n > 0) {
                const double need_gb = kb_per_site * double(n) / 1048576;
                const double slope = xs.size() >= 2 ? std::max(1.0, loglog_slope(xs, ts)) : 1.0;
                const double need_s = last_t * std::pow(double(n) / last_n, slope);
                const double avail_gb = double(mem_available_kb()) / 1048576;
                if (need_gb > memory_gb || need_gb > 0.8 * avail_gb)
                    r.status = format("not run: would need about %.1f GB (%.1f KB a site "
                                      "measured at n = %.0f), over the limit of %.0f GB "
                                      "(MemAvailable %.1f GB)",
                                      need_gb, kb_per_site, last_n, memory_gb, avail_gb);
                else if (need_s > limit)
                    r.status = format("not run: would take about %.0f s (%.1f s at n = %.0f, "
                                      "slope %.2f), over the limit of %.0f s",
                                      need_s, last_t, last_n, slope, limit);
            }
            if (r.status == "ok") {
                const std::string cmd =
                    format("timeout -s KILL %.0f '%s' --child %s %ld %d %g 2>&1", limit,
                           std::string(exe, std::size_t(exe_len)).c_str(), s.type.c_str(), n,
                           cgal ? 1 : 0, memory_gb);
                const auto t0 = Clock::now();
                const std::string o = command_output(cmd);
                r.wall = seconds(t0);
                const std::size_t at = o.find("RESULT ");
                if (at != std::string::npos) {
                    std::istringstream in(o.substr(at + 7));
                    in >> r.time >> r.boxes >> r.leaves >> r.graph_boxes >> r.unresolved >>
                        r.max_depth >> r.rss_scene >> r.hwm >> r.area >> r.cgal_time >> r.warm >>
                        r.cgal_area;
                    r.ok = bool(in);
                    if (!r.ok)
                        r.status = "failed: unreadable result";
                } else if (o.find("OOM") != std::string::npos) {
                    r.status = format("out of memory at the limit of %.0f GB", memory_gb);
                } else if (r.wall >= limit - 1) {
                    r.status = format("stopped at the time limit of %.0f s", limit);
                } else {
                    std::string msg = o.substr(0, o.find('\n'));
                    r.status = "failed: " + (msg.empty() ? std::string("no output") : msg);
                }
                if (r.ok) {
                    xs.push_back(double(n));
                    ts.push_back(r.time);
                    kb_per_site = double(r.hwm) / double(n);
                    last_n = double(n);
                    last_t = r.time;
                } else {
                    stop = format("n = %ld was ", n) + r.status;
                }
            }
            std::fprintf(stderr, "bench_diagram: %s %s n=%ld: %s (elapsed %.0f s)\n",
                         s.part.c_str(), s.type.c_str(), n,
                         r.ok ? format("%.2f s, peak %.0f MB, CGAL %.4f s", r.time,
                                       double(r.hwm) / 1024, r.cgal_time)
                                    .c_str()
                              : r.status.c_str(),
                         elapsed());
            all.push_back(r);
        }
        if (xs.size() >= 2)
            slopes.emplace_back(s.type, loglog_slope(xs, ts));
    }

    // Outputs.
    std::string csv = "part,type,n,status,time_s,warm_time_s,boxes,leaves,graph_boxes,max_depth,"
                      "unresolved,area,peak_rss_kb,scene_rss_kb,wall_s,cgal,cgal_time_s,"
                      "cgal_area,algvor_over_cgal," +
                      machine_csv_header() + "\n";
    json rows = json::array();
    for (const Measure& r : all) {
        const double ratio = r.ok && r.cgal_time > 0 ? r.time / r.cgal_time : -1;
        if (r.ok)
            csv += r.part + "," + r.type + "," + std::to_string(r.n) + ",ok," +
                   format("%.6f,%.6f,%ld,%ld,%ld,%d,%ld,%.12g,%ld,%ld,%.3f,", r.time, r.warm,
                          r.boxes, r.leaves, r.graph_boxes, r.max_depth, r.unresolved, r.area,
                          r.hwm, r.rss_scene, r.wall) +
                   csv_field(r.cgal_what) + "," +
                   format("%.6f,%.12g,%.3f,", r.cgal_time, r.cgal_area, ratio) +
                   machine_csv_values(m) + "\n";
        else
            csv += r.part + "," + r.type + "," + std::to_string(r.n) + "," + csv_field(r.status) +
                   ",,,,,,,,,,," + format("%.3f,", r.wall) + csv_field(r.cgal_what) + ",,,," +
                   machine_csv_values(m) + "\n";
        json j = {{"part", r.part},
                  {"type", r.type},
                  {"n", r.n},
                  {"status", r.status},
                  {"cgal", r.cgal_what}};
        if (r.ok)
            j.update({{"time_s", r.time},
                      {"warm_time_s", r.warm},
                      {"boxes", r.boxes},
                      {"leaves", r.leaves},
                      {"graph_boxes", r.graph_boxes},
                      {"max_depth", r.max_depth},
                      {"unresolved", r.unresolved},
                      {"area", r.area},
                      {"peak_rss_kb", r.hwm},
                      {"scene_rss_kb", r.rss_scene},
                      {"cgal_time_s", r.cgal_time},
                      {"cgal_area", r.cgal_area},
                      {"algvor_over_cgal", ratio}});
        rows.push_back(j);
    }
    std::string md =
        format("Measured %s on %s (%u cores, %.0f GB), %s, flags `%s`, %s, algvor `%s`; "
               "one thread; random scenes of seed 1 in [-2, 2]^2, eps 0.001, max "
               "box 0.05, default mode. Limits per run: %.0f s wall-clock, %.0f GB "
               "resident (extrapolated), %.0f GB address space.%s\n\n",
               m.date.c_str(), m.cpu.c_str(), m.cores, m.memory_gb, m.compiler.c_str(),
               m.flags.c_str(), m.allocator.c_str(), m.revision.c_str(), limit, memory_gb,
               2.5 * memory_gb, quick ? " **Quick mode.**" : "");
    md += "| sites | n | algvor s (cold) | warm s | boxes | leaves | graph_boxes | max depth | "
          "unresolved | peak RSS MB | KB / site | CGAL | CGAL s | algvor / CGAL |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Measure& r : all) {
        if (!r.ok) {
            md +=
                format("| %s | %ld | **%s** |||||||||||\n", r.type.c_str(), r.n, r.status.c_str());
            continue;
        }
        md += format("| %s | %ld | %.3f | %s | %ld | %ld | %ld | %d | %ld | %.0f | %.1f | %s | "
                     "%s | %s |\n",
                     r.type.c_str(), r.n, r.time, r.warm > 0 ? format("%.3f", r.warm).c_str() : "-",
                     r.boxes, r.leaves, r.graph_boxes, r.max_depth, r.unresolved,
                     double(r.hwm) / 1024, double(r.hwm) / double(r.n), r.cgal_what.c_str(),
                     r.cgal_time > 0 ? format("%.4f", r.cgal_time).c_str() : "-",
                     r.cgal_time > 0 ? format("%.0f", r.time / r.cgal_time).c_str() : "-");
    }
    md += "\n";
    for (const auto& [type, slope] : slopes)
        md += format("- log-log slope of the cold time against n, %s: %.2f\n", type.c_str(), slope);
    md += "- CGAL's clipped cells sum to the domain's area (16) in every run where they are "
          "computed: ";
    bool areas_ok = true;
    for (const Measure& r : all)
        if (r.ok && r.cgal_area >= 0 && std::abs(r.cgal_area - 16) > 1e-6)
            areas_ok = false;
    md += areas_ok ? "yes.\n" : "**no** (see scaling.csv).\n";

    try {
        std::filesystem::create_directories(out);
        write_file_atomically(out + "/scaling.csv", csv);
        write_file_atomically(out + "/scaling.json", json{{"machine", to_json(m)},
                                                          {"mode", quick ? "quick" : "full"},
                                                          {"limit_s", limit},
                                                          {"memory_gb", memory_gb},
                                                          {"rows", rows}}
                                                             .dump(1) +
                                                         "\n");
        write_file_atomically(out + "/scaling.md", md);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_diagram: error: %s\n", e.what());
        return 1;
    }
    std::fprintf(stderr, "bench_diagram: wrote %s/scaling.{csv,json,md}\n", out.c_str());
    return 0;
}
