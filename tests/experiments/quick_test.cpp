// The reproduction harness in quick mode, through the real binaries: `table1 --quick` and
// `figures --quick`. Checks what a reader of papers/emm2013/REPRODUCTION.md relies on:
// - table1.csv has the documented columns, one row per scene and mode that the quick plan of
//   papers/emm2013/settings.json asks for (computed here from the settings, not taken from
//   the harness), every field of every row filled, every run finished;
// - the paper's columns are papers/emm2013/table1.csv's numbers (read here independently);
// - the statistics obey their definitions (graph_boxes <= leaves <= boxes, bisector_boxes <=
//   leaves, cells <= n) and the cells tile the domain (their areas sum to 16);
// - the Markdown table has one row per (diagram, n) with every cell filled;
// - a second run of one scene gives the same statistics (deterministic but for the times);
// - figures makes Figure 1 with its boxes overlay and Figure 5 with offset curves, and
//   reports the Apollonius and ellipse figures as pictures or as pending, never neither; a
//   picture made draws its sites' curves, and every diagram drawn passed `verify` (wrong 0);
// - `bench_diagram --quick` runs every scene of its plan (no row failed or skipped: a child
//   that cannot read its scene once left the anisotropic rows failed in a full run) and each
//   diagram's cells, and CGAL's where computed, tile the domain.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string paper_dir = ALGVOR_SOURCE_DIR "/papers/emm2013";

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    return o.str();
}

// RFC 4180 fields of one line (quotes around fields with commas).
std::vector<std::string> csv_fields(const std::string& line) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
                f.back() += '"', ++i;
            else if (c == '"')
                quoted = false;
            else
                f.back() += c;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            f.emplace_back();
        } else {
            f.back() += c;
        }
    }
    return f;
}

struct Csv {
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::string>> rows;
    std::vector<std::size_t> widths; ///< fields per row
};

Csv read_csv(const fs::path& p) {
    std::ifstream in(p);
    REQUIRE(in);
    Csv c;
    std::string line;
    REQUIRE(std::getline(in, line));
    c.header = csv_fields(line);
    while (std::getline(in, line)) {
        const std::vector<std::string> f = csv_fields(line);
        c.widths.push_back(f.size());
        std::map<std::string, std::string> row;
        for (std::size_t k = 0; k < f.size() && k < c.header.size(); ++k)
            row[c.header[k]] = f[k];
        c.rows.push_back(row);
    }
    return c;
}

int run(const std::string& cmd) {
    const int status = std::system((cmd + " 2>/dev/null").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& tag) {
        path = fs::temp_directory_path() /
               ("algvor-experiments-" + tag + "-" + std::to_string(::getpid()));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

long as_long(const std::string& s) {
    return std::stol(s);
}

const std::vector<std::string> statistics = {"boxes",
                                             "leaves",
                                             "graph_boxes",
                                             "bisector_boxes",
                                             "max_depth",
                                             "escalations_ball",
                                             "escalations_exact",
                                             "unresolved",
                                             "vertices",
                                             "edges",
                                             "cells_nonempty",
                                             "area"};

} // namespace

TEST_CASE("table1 --quick: the CSV, the JSON and the Markdown table", "[experiments]") {
    TempDir dir("table1");
    REQUIRE(run(std::string("'") + ALGVOR_TABLE1_EXE + "' --quick --out '" + dir.path.string() +
                "'") == 0);

    // What the quick plan asks for, from the settings.
    std::ifstream sin(paper_dir + "/settings.json");
    const nlohmann::json settings = nlohmann::json::parse(sin);
    const nlohmann::json& quick = settings.at("modes").at("quick");
    std::set<std::tuple<std::string, long, long, std::string>> expected;
    for (const nlohmann::json& t : settings.at("stated").at("types")) {
        const std::string type = t.get<std::string>();
        nlohmann::json ns = quick.at("n");
        if (quick.contains("per_type") && quick.at("per_type").contains(type) &&
            quick.at("per_type").at(type).contains("n"))
            ns = quick.at("per_type").at(type).at("n");
        for (const nlohmann::json& n : ns)
            for (long seed = 1; seed <= quick.at("seeds").get<long>(); ++seed)
                for (const char* mode : {"paper", "default"})
                    expected.insert({type, n.get<long>(), seed, mode});
    }
    REQUIRE(!expected.empty());

    // The paper's numbers, read here.
    std::map<std::pair<std::string, long>, std::pair<std::string, std::string>> paper;
    std::map<std::pair<std::string, long>, std::string> paper_name;
    {
        std::ifstream pin(paper_dir + "/table1.csv");
        std::string line;
        std::getline(pin, line);
        while (std::getline(pin, line)) {
            const std::vector<std::string> f = csv_fields(line);
            REQUIRE(f.size() == 5);
            paper[{f[1], as_long(f[2])}] = {f[3], f[4]};
            paper_name[{f[1], as_long(f[2])}] = f[0];
        }
    }
    REQUIRE(paper.size() == 20);

    const Csv c = read_csv(dir.path / "table1.csv");
    const std::vector<std::string> header_start = {"type",
                                                   "diagram",
                                                   "n",
                                                   "seed",
                                                   "mode",
                                                   "runs",
                                                   "time_median_s",
                                                   "time_min_s",
                                                   "time_max_s",
                                                   "time_subdivision_s",
                                                   "time_reconstruction_s",
                                                   "boxes",
                                                   "leaves",
                                                   "graph_boxes",
                                                   "bisector_boxes",
                                                   "max_depth",
                                                   "escalations_ball",
                                                   "escalations_exact",
                                                   "unresolved",
                                                   "vertices",
                                                   "edges",
                                                   "cells_nonempty",
                                                   "area",
                                                   "peak_rss_kb",
                                                   "wall_s",
                                                   "status",
                                                   "paper_time_s",
                                                   "paper_boxes",
                                                   "revision",
                                                   "date",
                                                   "cpu",
                                                   "cores",
                                                   "compiler",
                                                   "flags",
                                                   "allocator"};
    CHECK(c.header == header_start);
    std::set<std::tuple<std::string, long, long, std::string>> got;
    for (std::size_t k = 0; k < c.rows.size(); ++k) {
        const auto& r = c.rows[k];
        INFO("row " << k + 2 << ": " << r.at("type") << " n=" << r.at("n") << " " << r.at("mode"));
        CHECK(c.widths[k] == c.header.size());
        for (const std::string& h : c.header) {
            INFO("column " << h);
            CHECK(!r.at(h).empty());
        }
        CHECK(r.at("status") == "ok");
        const long n = as_long(r.at("n"));
        got.insert({r.at("type"), n, as_long(r.at("seed")), r.at("mode")});
        const auto key = std::make_pair(r.at("type"), n);
        REQUIRE(paper.count(key));
        CHECK(r.at("paper_time_s") == paper[key].first);
        CHECK(r.at("paper_boxes") == paper[key].second);
        CHECK(r.at("diagram") == paper_name[key]);
        CHECK(as_long(r.at("graph_boxes")) <= as_long(r.at("leaves")));
        CHECK(as_long(r.at("leaves")) <= as_long(r.at("boxes")));
        CHECK(as_long(r.at("bisector_boxes")) <= as_long(r.at("leaves")));
        CHECK(as_long(r.at("graph_boxes")) > 0);
        CHECK(as_long(r.at("cells_nonempty")) <= n);
        CHECK(as_long(r.at("cells_nonempty")) > 0);
        CHECK(std::abs(std::stod(r.at("area")) - 16.0) < 1e-6);
        CHECK(std::stod(r.at("time_median_s")) > 0);
        CHECK(std::stod(r.at("time_min_s")) <= std::stod(r.at("time_median_s")));
        CHECK(std::stod(r.at("time_median_s")) <= std::stod(r.at("time_max_s")));
        CHECK(r.at("revision") != "unknown");
    }
    CHECK(got == expected);
    CHECK(c.rows.size() == expected.size());

    // The JSON carries the machine and one row per CSV row.
    std::ifstream jin(dir.path / "table1.json");
    const nlohmann::json j = nlohmann::json::parse(jin);
    for (const char* key : {"cpu", "cores", "compiler", "flags", "allocator", "revision", "date"})
        CHECK(j.at("machine").contains(key));
    // The allocator the timings were made on, read from the running table1: with jemalloc,
    // its setting of huge pages (src/cli/allocator.cpp) must have been taken up, not silently
    // dropped. (Whether the kernel then gives them is the machine's: the description ends
    // with its transparent_hugepage setting, and jemalloc keeps "always" even under "never".)
    const std::string allocator = j.at("machine").at("allocator");
#if ALGVOR_EXPECT_JEMALLOC
    CHECK(allocator.rfind("jemalloc ", 0) == 0);
    CHECK(allocator.find("thp always") != std::string::npos);
#else
    CHECK(allocator == "system malloc");
#endif
    CHECK(j.at("rows").size() == c.rows.size());
    CHECK(j.at("mode") == "quick");

    // The Markdown table: one row per (type, n), 13 cells, none empty.
    std::set<std::pair<std::string, long>> pairs;
    for (const auto& e : expected)
        pairs.insert({std::get<0>(e), std::get<1>(e)});
    const std::string md = slurp(dir.path / "table1.md");
    std::istringstream lines(md);
    std::string line;
    std::size_t table_rows = 0;
    bool in_first = false, seen_first = false;
    while (std::getline(lines, line)) {
        const bool is_row = line.rfind("|", 0) == 0;
        if (!is_row) {
            if (in_first)
                break;
            continue;
        }
        in_first = seen_first = true;
        if (line.rfind("| diagram", 0) == 0 || line.rfind("|---", 0) == 0)
            continue;
        std::vector<std::string> cells;
        std::stringstream ss(line.substr(1));
        std::string cell;
        while (std::getline(ss, cell, '|'))
            cells.push_back(cell);
        INFO(line);
        REQUIRE(cells.size() == 13);
        for (const std::string& x : cells)
            CHECK(x.find_first_not_of(' ') != std::string::npos);
        CHECK(line.find("not reached") == std::string::npos);
        ++table_rows;
    }
    CHECK(seen_first);
    CHECK(table_rows == pairs.size());

    // Determinism: one scene again, in a separate invocation.
    TempDir again("table1-again");
    REQUIRE(run(std::string("'") + ALGVOR_TABLE1_EXE + "' --quick --types point --n 50 --out '" +
                again.path.string() + "'") == 0);
    const Csv c2 = read_csv(again.path / "table1.csv");
    REQUIRE(c2.rows.size() == 2);
    for (const auto& r2 : c2.rows)
        for (const auto& r : c.rows)
            if (r.at("type") == r2.at("type") && r.at("n") == r2.at("n") &&
                r.at("seed") == r2.at("seed") && r.at("mode") == r2.at("mode"))
                for (const std::string& s : statistics) {
                    INFO(r.at("mode") << " " << s);
                    CHECK(r.at(s) == r2.at(s));
                }
}

TEST_CASE("figures: Figure 1 with boxes, Figure 5 with offset curves, the rest made or pending",
          "[experiments]") {
    TempDir dir("figures");
    REQUIRE(run(std::string("'") + ALGVOR_FIGURES_EXE + "' --quick --out '" + dir.path.string() +
                "'") == 0);
    for (const char* mode : {"paper", "default"}) {
        const std::string svg =
            slurp(dir.path / (std::string("fig1-anisotropic-boxes-") + mode + ".svg"));
        INFO(mode);
        CHECK(svg.find("<g id=\"boxes\"") != std::string::npos);
        CHECK(svg.find("</svg>") != std::string::npos);
    }
    const std::string fig5 = slurp(dir.path / "fig5-mixed-offsets.svg");
    const std::size_t off = fig5.find("<g id=\"offsets\"");
    REQUIRE(off != std::string::npos);
    // Many curve pieces, and the group lies inside the document.
    CHECK(std::count(fig5.begin() + long(off), fig5.end(), 'M') > 1000);
    CHECK(fig5.find("</svg>") > off);
    const std::string md = slurp(dir.path / "figures.md");
    for (const char* key : {"apollonius", "ellipses"}) {
        INFO(key);
        const bool made = fs::exists(dir.path / (std::string(key) + ".svg"));
        const std::size_t at =
            md.find(key == std::string("apollonius") ? "Apollonius" : "ellipses");
        REQUIRE(at != std::string::npos);
        const std::size_t next = md.find("### ", at);
        const std::string section = md.substr(at, next == std::string::npos ? next : next - at);
        CHECK(made != (section.find("**Pending**") != std::string::npos));
        if (made)
            CHECK(slurp(dir.path / (std::string(key) + ".svg")).find("<g id=\"shapes\"") !=
                  std::string::npos);
    }
    // Each diagram's verify line says wrong 0.
    long checked = 0;
    for (std::size_t k = md.find("`verify` (20000 samples): "); k != std::string::npos;
         k = md.find("`verify` (20000 samples): ", k + 1)) {
        ++checked;
        CHECK(md.compare(k + 26, 8, "wrong 0,") == 0);
    }
    CHECK(checked >= 3); // Figure 1 twice and Figure 5 at least
}

TEST_CASE("bench_diagram --quick: every run of the plan finishes and tiles the domain",
          "[experiments]") {
    TempDir dir("bench");
    REQUIRE(run(std::string("'") + ALGVOR_BENCH_EXE + "' --quick --out '" + dir.path.string() +
                "'") == 0);
    const Csv c = read_csv(dir.path / "scaling.csv");
    // The quick plan (bench_diagram.cpp): point 10^3 and 10^4, anisotropic, power, circle 10^3.
    std::multiset<std::string> types;
    for (const auto& row : c.rows) {
        const std::string what = row.at("type") + " n = " + row.at("n");
        INFO(what << ": " << row.at("status"));
        types.insert(row.at("type"));
        CHECK(row.at("status") == "ok");
        if (row.at("status") != "ok")
            continue;
        CHECK(std::fabs(std::stod(row.at("area")) - 16) <= 1e-9);
        CHECK(as_long(row.at("graph_boxes")) <= as_long(row.at("leaves")));
        CHECK(as_long(row.at("leaves")) <= as_long(row.at("boxes")));
        if (std::stod(row.at("cgal_area")) >= 0) // -1: not computed (none, or a graph only)
            CHECK(std::fabs(std::stod(row.at("cgal_area")) - 16) <= 1e-6);
    }
    CHECK(types == std::multiset<std::string>{"point", "point", "anisotropic", "power", "circle"});
}
