// table1: the paper's Table 1 (Euclidean, anisotropic, l_4 and l_8 diagrams of 50 to 800
// random sites in [-2, 2]^2, eps 0.001, max box 0.05) rerun beside the paper's numbers.
//
//   table1 [--quick] [--out DIR] [--types T,T..] [--n N,N..] [--seeds K] [--runs R]
//          [--limit S] [--paper-dir DIR]
//
// Settings and the paper's figures are data: papers/emm2013/settings.json (domain, eps,
// max_box, n, types; the full and quick plans: seeds, runs, per-type exceptions) and
// papers/emm2013/table1.csv. Each scene is random_scene_json(type, n, seed, domain) with
// seeds 1..K, run R times in the paper's mode (`--paper`: Algorithms 1-2 as published) and in
// the default mode, each scene and mode in a child process under the plan's wall-clock limit
// (--limit S overrides it) and address-space limit. Outputs in DIR (default out/table1):
//   table1.csv  one row per scene and mode: every run's median/min/max time, the statistics
//               (boxes, leaves, graph_boxes, bisector_boxes, max_depth, escalations,
//               unresolved, vertices, edges), the paper's time and boxes, and the machine;
//   table1.json the same rows, the summary, the settings used and the machine;
//   table1.md   the table: per diagram and n, the paper's time and boxes beside ours (median
//               over seeds of the median over runs), speed-up and box ratio, both modes;
//               then the details (leaves, depth, escalations, unresolved).
// Everything but the times and the date is deterministic. The outputs are rewritten after
// every (type, n), so an interrupted run leaves what it measured. A progress line per run
// goes to standard error. Exit status: 0 done, 2 bad usage or settings, 1 failure.
#include "experiments/harness.hpp"

#include "src/io/files.hpp"
#include "src/scene/random.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace algvor;
using namespace algvor::experiments;
using nlohmann::json;

namespace {

struct Plan {
    std::string type;
    std::vector<long> ns;
    int seeds = 1, runs = 1;
    double limit_s = 600, memory_gb = 8; ///< per scene and mode, all its runs together
};

struct Row {
    std::string type, diagram, mode;
    long n = 0;
    std::uint64_t seed = 0;
    int runs = 1; ///< planned
    bool ok = false;
    std::string status; ///< "ok", what stopped the run, or why it was not run
    Run run;            ///< when ok
    long peak_rss_kb = -1;
    double wall_s = 0;
    const PaperRow* paper = nullptr;
};

std::vector<long> as_ns(const json& j) {
    std::vector<long> ns;
    for (const json& v : j)
        ns.push_back(v.get<long>());
    return ns;
}

// The plan of each type: the mode's defaults, its per-type exceptions, then the command line.
std::vector<Plan> make_plans(const json& settings, bool quick,
                             const std::vector<std::string>& types, const std::vector<long>& ns_cli,
                             int seeds_cli, int runs_cli, double limit_cli) {
    const json& stated = settings.at("stated");
    const json& mode = settings.at("modes").at(quick ? "quick" : "full");
    std::vector<Plan> plans;
    for (const std::string& t : types) {
        Plan p;
        p.type = t;
        p.ns = as_ns(mode.contains("n") ? mode.at("n") : stated.at("n"));
        p.seeds = mode.at("seeds").get<int>();
        p.runs = mode.at("runs").get<int>();
        p.limit_s = mode.at("limit_s").get<double>();
        p.memory_gb = mode.at("memory_gb").get<double>();
        if (mode.contains("per_type") && mode.at("per_type").contains(t)) {
            const json& o = mode.at("per_type").at(t);
            if (o.contains("n"))
                p.ns = as_ns(o.at("n"));
            if (o.contains("seeds"))
                p.seeds = o.at("seeds").get<int>();
            if (o.contains("runs"))
                p.runs = o.at("runs").get<int>();
            if (o.contains("limit_s"))
                p.limit_s = o.at("limit_s").get<double>();
        }
        if (!ns_cli.empty())
            p.ns = ns_cli;
        if (seeds_cli > 0)
            p.seeds = seeds_cli;
        if (runs_cli > 0)
            p.runs = runs_cli;
        if (limit_cli > 0)
            p.limit_s = limit_cli;
        plans.push_back(p);
    }
    return plans;
}

std::string csv_header() {
    return "type,diagram,n,seed,mode,runs,time_median_s,time_min_s,time_max_s,"
           "time_subdivision_s,time_reconstruction_s,boxes,leaves,graph_boxes,bisector_boxes,"
           "max_depth,escalations_ball,escalations_exact,unresolved,vertices,edges,"
           "cells_nonempty,area,peak_rss_kb,wall_s,status,paper_time_s,paper_boxes," +
           machine_csv_header() + "\n";
}

std::string csv_row(const Row& r, const Machine& m) {
    const Stats& s = r.run.stats;
    std::string stats = std::string(17, ','); // 18 empty statistics fields when not ok
    if (r.ok) {
        const auto mm = std::minmax_element(r.run.times.begin(), r.run.times.end());
        stats = format("%zu,%.6f,%.6f,%.6f,%.6f,%.6f,", r.run.times.size(), r.run.median(),
                       *mm.first, *mm.second, s.time_subdivision, s.time_reconstruction) +
                std::to_string(s.boxes) + "," + std::to_string(s.leaves) + "," +
                std::to_string(s.graph_boxes) + "," + std::to_string(s.bisector_boxes) + "," +
                std::to_string(s.max_depth) + "," + std::to_string(s.escalations_ball) + "," +
                std::to_string(s.escalations_exact) + "," + std::to_string(s.unresolved) + "," +
                std::to_string(r.run.vertices) + "," + std::to_string(r.run.edges) + "," +
                std::to_string(r.run.cells_nonempty) + "," + format("%.12g", r.run.area);
    }
    return r.type + "," + csv_field(r.diagram) + "," + std::to_string(r.n) + "," +
           std::to_string(r.seed) + "," + r.mode + "," + stats + "," +
           std::to_string(r.peak_rss_kb) + "," + format("%.3f", r.wall_s) + "," +
           csv_field(r.status) + "," + format("%g", r.paper->time_s) + "," +
           std::to_string(r.paper->boxes) + "," + machine_csv_values(m) + "\n";
}

json row_json(const Row& r) {
    json j = {{"type", r.type},
              {"diagram", r.diagram},
              {"n", r.n},
              {"seed", r.seed},
              {"mode", r.mode},
              {"status", r.status},
              {"wall_s", r.wall_s},
              {"peak_rss_kb", r.peak_rss_kb},
              {"paper", {{"time_s", r.paper->time_s}, {"boxes", r.paper->boxes}}}};
    if (!r.ok)
        return j;
    const Stats& s = r.run.stats;
    j.update({{"times_s", r.run.times},
              {"time_median_s", r.run.median()},
              {"time_subdivision_s", s.time_subdivision},
              {"time_reconstruction_s", s.time_reconstruction},
              {"boxes", s.boxes},
              {"leaves", s.leaves},
              {"graph_boxes", s.graph_boxes},
              {"bisector_boxes", s.bisector_boxes},
              {"max_depth", s.max_depth},
              {"escalations", {{"ball", s.escalations_ball}, {"exact", s.escalations_exact}}},
              {"unresolved", s.unresolved},
              {"vertices", r.run.vertices},
              {"edges", r.run.edges},
              {"cells_nonempty", r.run.cells_nonempty},
              {"area", r.run.area}});
    return j;
}

// The rows of one (type, n, mode) over its seeds; the statistics over the seeds that finished.
struct Summary {
    std::string type, diagram, mode;
    long n = 0;
    int seeds = 0, ok_seeds = 0, runs = 0;
    std::string status; ///< "ok" when every seed finished, else the first other status
    double time = 0, time_lo = 0, time_hi = 0; ///< median / min / max over seeds of the medians
    double graph_boxes = 0, boxes = 0, leaves = 0, bisector_boxes = 0; ///< medians over seeds
    int max_depth = 0;                                                 ///< max over seeds
    long esc_ball = 0, esc_exact = 0, unresolved = 0;                  ///< sums over seeds
    double peak_rss_mb = 0;                                            ///< max over seeds
    const PaperRow* paper = nullptr;
};

std::vector<Summary> summarise(const std::vector<Row>& rows) {
    std::vector<Summary> out;
    std::map<std::tuple<std::string, long, std::string>, std::vector<const Row*>> groups;
    std::vector<std::tuple<std::string, long, std::string>> order;
    for (const Row& r : rows) {
        const auto key = std::make_tuple(r.type, r.n, r.mode);
        if (!groups.count(key))
            order.push_back(key);
        groups[key].push_back(&r);
    }
    for (const auto& key : order) {
        const std::vector<const Row*>& g = groups[key];
        Summary s;
        s.type = g[0]->type;
        s.diagram = g[0]->diagram;
        s.mode = g[0]->mode;
        s.n = g[0]->n;
        s.paper = g[0]->paper;
        s.seeds = int(g.size());
        s.runs = g[0]->runs;
        s.status = "ok";
        std::vector<double> t, gb, b, l, bb;
        for (const Row* r : g) {
            s.peak_rss_mb = std::max(s.peak_rss_mb, double(r->peak_rss_kb) / 1024);
            if (!r->ok) {
                if (s.status == "ok")
                    s.status = r->status;
                continue;
            }
            ++s.ok_seeds;
            t.push_back(r->run.median());
            gb.push_back(double(r->run.stats.graph_boxes));
            b.push_back(double(r->run.stats.boxes));
            l.push_back(double(r->run.stats.leaves));
            bb.push_back(double(r->run.stats.bisector_boxes));
            s.max_depth = std::max(s.max_depth, r->run.stats.max_depth);
            s.esc_ball += r->run.stats.escalations_ball;
            s.esc_exact += r->run.stats.escalations_exact;
            s.unresolved += r->run.stats.unresolved;
        }
        if (s.ok_seeds > 0) {
            s.time = median(t);
            s.time_lo = *std::min_element(t.begin(), t.end());
            s.time_hi = *std::max_element(t.begin(), t.end());
            s.graph_boxes = median(gb);
            s.boxes = median(b);
            s.leaves = median(l);
            s.bisector_boxes = median(bb);
        }
        out.push_back(s);
    }
    return out;
}

// The paper's times, as printed (two or three digits).
std::string seconds_text(double t) {
    return t >= 10 ? format("%.1f", t) : t >= 0.1 ? format("%.2f", t) : format("%.3f", t);
}

// Our times to three significant digits: near a target (issue 3's 15 ms at n = 800) two
// digits hide which side of it a median is (0.0147 s printed as 0.015).
std::string measured_seconds_text(double t) {
    return t >= 10 ? format("%.1f", t) : format("%#.3g", t);
}

// The time, speed-up, boxes and ratio cells of one mode; a mode that did not finish on any
// seed says why in the time cell and "not reached" in the others.
std::string mode_cells(const Summary& s) {
    if (s.ok_seeds == 0)
        return "**" + s.status + "** | not reached | not reached | not reached";
    std::string note = s.ok_seeds < s.seeds ? format(" (%d of %d seeds; other: %s)", s.ok_seeds,
                                                     s.seeds, s.status.c_str())
                                            : "";
    const double up = s.paper->time_s / s.time;
    return measured_seconds_text(s.time) + note + " | " +
           format(up >= 10    ? "%.0fx"
                  : up >= 1   ? "%.1fx"
                  : up >= 0.1 ? "%.2fx"
                              : "%.3fx",
                  up) +
           " | " + format("%.0f", s.graph_boxes) + " | " +
           format("%.2f", s.graph_boxes / double(s.paper->boxes));
}

std::string markdown(const std::vector<Summary>& sums, const Machine& m, bool quick) {
    std::string o;
    o += format(
        "Measured %s on %s (%u cores, %.0f GB), %s, flags `%s`, %s, algvor `%s`; one thread. "
        "%s\n\n",
        m.date.c_str(), m.cpu.c_str(), m.cores, m.memory_gb, m.compiler.c_str(), m.flags.c_str(),
        m.allocator.c_str(), m.revision.c_str(),
        quick ? "**Quick mode** (few sizes, one seed, one run): a smoke test of the "
                "harness, not the reproduction."
              : "Full mode.");
    o += "| diagram | n | paper s | ours s | speed-up | paper boxes | ours graph_boxes | "
         "ratio | `--paper` s | speed-up | `--paper` graph_boxes | ratio | seeds x runs |\n";
    o += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Summary& d : sums) {
        if (d.mode != "default")
            continue;
        const Summary* p = nullptr;
        for (const Summary& s : sums)
            if (s.mode == "paper" && s.type == d.type && s.n == d.n)
                p = &s;
        if (!p)
            continue;
        const std::string ours = mode_cells(d), theirs = mode_cells(*p);
        // Split "time | speed-up | boxes | ratio" around the paper's boxes column.
        const std::size_t cut = ours.find(" | ", ours.find(" | ") + 3);
        o += format("| %s | %ld | %s | %s | %ld | %s | %s | %d x %d |\n", d.diagram.c_str(), d.n,
                    seconds_text(d.paper->time_s).c_str(), ours.substr(0, cut).c_str(),
                    d.paper->boxes, ours.substr(cut + 3).c_str(), theirs.c_str(), d.seeds,
                    std::max(d.runs, p->runs));
    }
    o += "\nspeed-up = paper's time / ours; ratio = our graph_boxes (leaves holding two or more "
         "fields) / the paper's boxes. Times: median over seeds of the median over runs; "
         "boxes: median over seeds. Each scene and mode runs in a child process under a time "
         "and memory limit; one that hits a limit is reported so, and larger n of the same "
         "type and mode are then not run.\n\n";
    o += "Details, per mode (time range: over the seeds' medians; depth: max over seeds; "
         "escalations and unresolved vertices: summed over seeds; peak RSS: max over seeds):\n\n";
    o += "| diagram | n | mode | time s (range) | boxes | leaves | graph_boxes | bisector_boxes | "
         "max depth | escalations ball/exact | unresolved | peak RSS MB |\n";
    o += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Summary& s : sums) {
        if (s.ok_seeds == 0) {
            o += format("| %s | %ld | %s | **%s** | not reached | not reached | not reached | "
                        "not reached | not reached | not reached | not reached | %s |\n",
                        s.diagram.c_str(), s.n, s.mode.c_str(), s.status.c_str(),
                        s.peak_rss_mb > 0 ? format("%.0f", s.peak_rss_mb).c_str() : "not run");
            continue;
        }
        o += format("| %s | %ld | %s | %s (%s-%s) | %.0f | %.0f | %.0f | %.0f | %d | %ld/%ld | "
                    "%ld | %.0f |\n",
                    s.diagram.c_str(), s.n, s.mode.c_str(), measured_seconds_text(s.time).c_str(),
                    measured_seconds_text(s.time_lo).c_str(),
                    measured_seconds_text(s.time_hi).c_str(), s.boxes, s.leaves, s.graph_boxes,
                    s.bisector_boxes, s.max_depth, s.esc_ball, s.esc_exact, s.unresolved,
                    s.peak_rss_mb);
    }
    return o;
}

json summary_json(const Summary& s) {
    json j = {{"type", s.type},
              {"diagram", s.diagram},
              {"n", s.n},
              {"mode", s.mode},
              {"seeds", s.seeds},
              {"ok_seeds", s.ok_seeds},
              {"runs", s.runs},
              {"status", s.status},
              {"peak_rss_mb", s.peak_rss_mb},
              {"paper", {{"time_s", s.paper->time_s}, {"boxes", s.paper->boxes}}}};
    if (s.ok_seeds == 0)
        return j;
    j.update({{"time_s", s.time},
              {"time_range_s", {s.time_lo, s.time_hi}},
              {"graph_boxes", s.graph_boxes},
              {"boxes", s.boxes},
              {"leaves", s.leaves},
              {"bisector_boxes", s.bisector_boxes},
              {"max_depth", s.max_depth},
              {"escalations", {{"ball", s.esc_ball}, {"exact", s.esc_exact}}},
              {"unresolved", s.unresolved},
              {"speed_up", s.paper->time_s / s.time},
              {"boxes_ratio", s.graph_boxes / double(s.paper->boxes)}});
    return j;
}

void write_outputs(const std::string& dir, const std::vector<Row>& rows, const Machine& m,
                   const json& settings_used, bool quick) {
    std::string csv = csv_header();
    json jrows = json::array(), jsum = json::array();
    for (const Row& r : rows) {
        csv += csv_row(r, m);
        jrows.push_back(row_json(r));
    }
    const std::vector<Summary> sums = summarise(rows);
    for (const Summary& s : sums)
        jsum.push_back(summary_json(s));
    const json j = {{"machine", to_json(m)},
                    {"mode", quick ? "quick" : "full"},
                    {"settings", settings_used},
                    {"summary", jsum},
                    {"rows", jrows}};
    write_file_atomically(dir + "/table1.csv", csv);
    write_file_atomically(dir + "/table1.json", j.dump(1) + "\n");
    write_file_atomically(dir + "/table1.md", markdown(sums, m, quick));
}

int usage() {
    std::fprintf(stderr, "usage: table1 [--quick] [--out DIR] [--types T,T..] [--n N,N..] "
                         "[--seeds K] [--runs R] [--limit S] [--paper-dir DIR]\n");
    return 2;
}

} // namespace

int main(int argc, char** argv) {
    bool quick = false;
    std::string out = "out/table1", pdir = paper_dir();
    std::vector<std::string> types_cli;
    std::vector<long> ns_cli;
    int seeds_cli = 0, runs_cli = 0;
    double limit_cli = 0;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            const bool has = i + 1 < argc;
            if (a == "--quick")
                quick = true;
            else if (a == "--out" && has)
                out = argv[++i];
            else if (a == "--paper-dir" && has)
                pdir = argv[++i];
            else if (a == "--types" && has)
                types_cli = comma_list(argv[++i]);
            else if (a == "--n" && has)
                for (const std::string& s : comma_list(argv[++i]))
                    ns_cli.push_back(std::stol(s));
            else if (a == "--seeds" && has)
                seeds_cli = std::stoi(argv[++i]);
            else if (a == "--runs" && has)
                runs_cli = std::stoi(argv[++i]);
            else if (a == "--limit" && has)
                limit_cli = std::stod(argv[++i]);
            else
                return usage();
        }
    } catch (const std::exception&) {
        return usage();
    }

    std::vector<PaperRow> paper;
    json settings;
    std::vector<Plan> plans;
    std::array<double, 4> domain{};
    double eps = 0, max_box = 0;
    try {
        paper = read_paper_table(pdir + "/table1.csv");
        settings = read_settings(pdir + "/settings.json");
        const json& st = settings.at("stated");
        for (std::size_t k = 0; k < 4; ++k)
            domain[k] = st.at("domain").at(k).get<double>();
        eps = st.at("eps").get<double>();
        max_box = st.at("max_box").get<double>();
        std::vector<std::string> types = types_cli;
        if (types.empty())
            for (const json& t : st.at("types"))
                types.push_back(t.get<std::string>());
        plans = make_plans(settings, quick, types, ns_cli, seeds_cli, runs_cli, limit_cli);
        for (const Plan& p : plans)
            for (long n : p.ns)
                if (!find_paper_row(paper, p.type, n))
                    throw std::runtime_error(pdir + "/table1.csv: no row for type " + p.type +
                                             " and n = " + std::to_string(n));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "table1: error: %s\n", e.what());
        return 2;
    }

    json used = {{"domain", domain}, {"eps", eps}, {"max_box", max_box}, {"plans", json::array()}};
    long total = 0;
    for (const Plan& p : plans) {
        used["plans"].push_back({{"type", p.type},
                                 {"n", p.ns},
                                 {"seeds", p.seeds},
                                 {"runs", p.runs},
                                 {"limit_s", p.limit_s},
                                 {"memory_gb", p.memory_gb}});
        total += long(p.ns.size()) * p.seeds * 2;
    }

    try {
        std::filesystem::create_directories(out);
        const Machine m = machine();
        std::vector<Row> rows;
        long done = 0;
        elapsed();
        for (const Plan& p : plans) {
            // Once a mode hits a limit at some n, larger n of that type and mode are not run.
            std::map<bool, std::string> stopped;
            for (long n : p.ns) {
                const PaperRow* pr = find_paper_row(paper, p.type, n);
                for (int k = 1; k <= p.seeds; ++k) {
                    const Scene scene =
                        parse_scene(random_scene_json(p.type, n, std::uint64_t(k), domain));
                    for (const bool paper_mode : {true, false}) {
                        Row r;
                        r.type = p.type;
                        r.diagram = pr->diagram;
                        r.mode = paper_mode ? "paper" : "default";
                        r.n = n;
                        r.seed = std::uint64_t(k);
                        r.runs = p.runs;
                        r.paper = pr;
                        ++done;
                        if (stopped.count(paper_mode)) {
                            r.status = "not run: " + stopped[paper_mode];
                        } else {
                            const Outcome oc =
                                run_isolated(scene, table1_options(eps, max_box, paper_mode),
                                             p.runs, p.limit_s, p.memory_gb);
                            r.ok = oc.ok;
                            r.status = oc.status;
                            r.run = oc.run;
                            r.peak_rss_kb = oc.peak_rss_kb;
                            r.wall_s = oc.wall_s;
                            if (!oc.ok && !stopped.count(paper_mode))
                                stopped[paper_mode] =
                                    format("n = %ld (seed %d) was ", n, k) + oc.status;
                        }
                        std::fprintf(stderr, "table1: [%ld/%ld] %s n=%ld seed %d %s: %s", done,
                                     total, p.type.c_str(), n, k,
                                     paper_mode ? "--paper" : "default",
                                     r.ok ? format("median %.3f s of %d run(s), graph_boxes %ld",
                                                   r.run.median(), p.runs, r.run.stats.graph_boxes)
                                                .c_str()
                                          : r.status.c_str());
                        std::fprintf(stderr, " (elapsed %.0f s)\n", elapsed());
                        rows.push_back(std::move(r));
                    }
                }
                write_outputs(out, rows, m, used, quick);
            }
        }
        std::fprintf(stderr, "table1: wrote %s/table1.{csv,json,md}\n", out.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "table1: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
