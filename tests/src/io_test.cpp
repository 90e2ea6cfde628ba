// Tests of src/io: GeoJSON writing and reading, SVG, atomic files, and the diagram verifier,
// on hand-made diagrams whose cells are known exactly.
#include "src/io/files.hpp"
#include "src/io/geojson.hpp"
#include "src/io/svg.hpp"
#include "src/io/verify.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

using namespace algvor;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::mt19937_64 test_rng(std::uint64_t salt) {
    return std::mt19937_64(std::uint64_t(Catch::rngSeed()) * 0x9E3779B97F4A7C15ULL + salt);
}

Ring ring(std::vector<Point2> pts) {
    pts.push_back(pts.front());
    return Ring{std::move(pts)};
}

/// Counter-clockwise rectangle.
Ring rect(double x0, double x1, double y0, double y1) {
    return ring({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

Ring reversed(Ring r) {
    std::reverse(r.pts.begin(), r.pts.end());
    return r;
}

/// A diagram with a hole, an empty cell, a cell of two pieces, awkward numbers and every
/// certificate (it need not tile: this is about the format).
Diagram sample_diagram() {
    Diagram d;
    d.domain = {-2, 2, -2, 2};
    d.eps = 0.001;
    d.max_box = 0.05;
    Cell c0;
    c0.site = 0;
    c0.polygons.push_back({rect(-2, 0, -2, 2), {reversed(rect(-1.5, -0.5, -0.5, 0.5))}});
    c0.area = 8 - 1;
    Cell c1; // empty
    c1.site = 1;
    Cell c2; // two pieces
    c2.site = 2;
    c2.polygons.push_back({rect(0, 2, -2, 0), {}});
    c2.polygons.push_back({rect(-1.5, -0.5, -0.5, 0.5), {}});
    c2.area = 5;
    Cell c3;
    c3.site = 3;
    c3.polygons.push_back(
        {ring(
             {{0, 0}, {2, 0}, {2, 2}, {1.0 / 3, 2}, {1e-300, 1.7976931348623157e308}, {-0.0, 0.1}}),
         {}});
    c3.area = 0.1 + 0.2;
    d.cells = {c0, c1, c2, c3};
    d.edges.push_back({{0, 2}, {{0, -2}, {0, 0}}});
    d.edges.push_back({{0, 3}, {{0, 0}, {0, 0.5}, {0, 2}}});
    d.edges.push_back({{2, 3}, {{0, 0}, {2, 0}}});
    d.vertices.push_back({{0, 0}, {0, 2, 3}, Certificate::interval});
    d.vertices.push_back({{0.25, -1.0 / 7}, {0, 1, 2}, Certificate::ball});
    d.vertices.push_back({{1, 1}, {0, 1, 2, 3}, Certificate::exact});
    d.vertices.push_back({{-1, 1}, {1, 2, 3}, Certificate::unresolved});
    d.stats.boxes = 1234;
    d.stats.leaves = 900;
    d.stats.graph_boxes = 300;
    d.stats.bisector_boxes = 350;
    d.stats.max_depth = 11;
    d.stats.escalations_ball = 7;
    d.stats.escalations_exact = 2;
    d.stats.unresolved = 1;
    d.stats.time_subdivision = 0.125;
    d.stats.time_reconstruction = 0.0625;
    d.stats.time_total = 0.25;
    return d;
}

/// Everything before the timings (the only part allowed to differ between runs).
std::string without_times(const std::string& text) {
    const auto k = text.find("\"time_s\"");
    REQUIRE(k != std::string::npos);
    return text.substr(0, k);
}

bool same_bits(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// The Euclidean diagram of the centres of an m x m grid of squares on `domain`: the cells
/// are the squares exactly. Edges between neighbours, vertices (exact: four cocircular sites)
/// at the inner corners. Sites numbered row by row from the bottom left.
struct GridCase {
    Scene scene;
    Diagram diagram;
};

GridCase grid_case(int m, std::array<double, 4> dom = {-2, 2, -2, 2}, int ring_points = 1) {
    GridCase g;
    g.scene.domain = g.diagram.domain = dom;
    g.scene.eps = g.diagram.eps = (dom[1] - dom[0]) / 4000;
    g.scene.max_box = g.diagram.max_box = (dom[1] - dom[0]) / 80;
    const double hx = (dom[1] - dom[0]) / m, hy = (dom[3] - dom[2]) / m;
    auto X = [&](int i) { return i == m ? dom[1] : dom[0] + i * hx; };
    auto Y = [&](int j) { return j == m ? dom[3] : dom[2] + j * hy; };
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
            const double cx = dom[0] + (i + 0.5) * hx, cy = dom[2] + (j + 0.5) * hy;
            Site s;
            s.type = SiteType::point;
            s.location = std::array<double, 2>{cx, cy};
            const Rational qx = Rational::from_double(cx), qy = Rational::from_double(cy);
            const Polynomial x = Polynomial::variable(2, 0), y = Polynomial::variable(2, 1);
            const Polynomial ex = x - Polynomial(2, qx), ey = y - Polynomial(2, qy);
            s.field = ex * ex + ey * ey;
            g.scene.sites.push_back(std::move(s));

            Cell c;
            c.site = j * m + i;
            // ring_points - 1 extra points on each side, as a reconstruction might leave
            std::vector<Point2> pts;
            const double x0 = X(i), x1 = X(i + 1), y0 = Y(j), y1 = Y(j + 1);
            const int k = ring_points;
            for (int t = 0; t < k; ++t)
                pts.push_back({x0 + (x1 - x0) * t / k, y0});
            for (int t = 0; t < k; ++t)
                pts.push_back({x1, y0 + (y1 - y0) * t / k});
            for (int t = 0; t < k; ++t)
                pts.push_back({x1 - (x1 - x0) * t / k, y1});
            for (int t = 0; t < k; ++t)
                pts.push_back({x0, y1 - (y1 - y0) * t / k});
            pts.push_back(pts.front());
            c.polygons.push_back({Ring{pts}, {}});
            c.area = (x1 - x0) * (y1 - y0);
            g.diagram.cells.push_back(std::move(c));
        }
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
            if (i + 1 < m)
                g.diagram.edges.push_back(
                    {{j * m + i, j * m + i + 1}, {{X(i + 1), Y(j)}, {X(i + 1), Y(j + 1)}}});
            if (j + 1 < m)
                g.diagram.edges.push_back(
                    {{j * m + i, (j + 1) * m + i}, {{X(i), Y(j + 1)}, {X(i + 1), Y(j + 1)}}});
            if (i + 1 < m && j + 1 < m)
                g.diagram.vertices.push_back(
                    {{X(i + 1), Y(j + 1)},
                     {j * m + i, j * m + i + 1, (j + 1) * m + i, (j + 1) * m + i + 1},
                     Certificate::exact});
        }
    return g;
}

Site field_site(const std::string& f, std::optional<std::array<double, 2>> loc = {}) {
    Site s;
    s.type = SiteType::polynomial;
    s.location = loc;
    s.field = Polynomial::parse(f, 2);
    return s;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// GeoJSON

TEST_CASE("GeoJSON: the FORMATS.md shape", "[io][geojson]") {
    const Diagram d = sample_diagram();
    const std::string text = to_geojson(d);
    const json j = json::parse(text);

    CHECK(j["type"] == "FeatureCollection");
    const json& f = j["features"];
    REQUIRE(f.size() == d.cells.size() + d.edges.size() + d.vertices.size());

    // cells first, in site order
    for (std::size_t i = 0; i < d.cells.size(); ++i) {
        const json& c = f[i];
        CHECK(c["type"] == "Feature");
        CHECK(c["geometry"]["type"] == "MultiPolygon");
        std::set<std::string> keys;
        for (const auto& [k, v] : c["properties"].items())
            keys.insert(k);
        CHECK(keys == std::set<std::string>{"kind", "site", "area"});
        CHECK(c["properties"]["kind"] == "cell");
        CHECK(c["properties"]["site"] == int(i));
        for (const json& poly : c["geometry"]["coordinates"])
            for (const json& r : poly) {
                REQUIRE(r.size() >= 4);
                CHECK(r.front() == r.back()); // closed
                for (const json& p : r)
                    CHECK(p.size() == 2);
            }
    }
    // the empty cell
    CHECK(f[1]["geometry"]["coordinates"].is_array());
    CHECK(f[1]["geometry"]["coordinates"].empty());
    CHECK(f[1]["properties"]["area"] == 0);
    CHECK(text.find("\"coordinates\": []") != std::string::npos);
    // the cell with a hole: one polygon of two rings; the two-piece cell: two polygons
    CHECK(f[0]["geometry"]["coordinates"].size() == 1);
    CHECK(f[0]["geometry"]["coordinates"][0].size() == 2);
    CHECK(f[2]["geometry"]["coordinates"].size() == 2);

    // then edges
    for (std::size_t e = 0; e < d.edges.size(); ++e) {
        const json& x = f[d.cells.size() + e];
        CHECK(x["geometry"]["type"] == "LineString");
        CHECK(x["properties"]["kind"] == "edge");
        CHECK(x["properties"]["sites"] == json::array({d.edges[e].sites[0], d.edges[e].sites[1]}));
        CHECK(x["geometry"]["coordinates"].size() == d.edges[e].pts.size());
    }
    // then vertices, with every certificate's name
    const std::vector<std::string> certs = {"interval", "ball", "exact", "unresolved"};
    for (std::size_t v = 0; v < d.vertices.size(); ++v) {
        const json& x = f[d.cells.size() + d.edges.size() + v];
        CHECK(x["geometry"]["type"] == "Point");
        CHECK(x["geometry"]["coordinates"].size() == 2);
        CHECK(x["properties"]["kind"] == "vertex");
        CHECK(x["properties"]["sites"] == json(d.vertices[v].sites));
        CHECK(x["properties"]["certificate"] == certs[v]);
    }

    // the foreign member
    const json& a = j["algvor"];
    CHECK(a["version"].is_string());
    CHECK(a["domain"] == json::array({-2, 2, -2, 2}));
    CHECK(a["eps"] == 0.001);
    CHECK(a["max_box"] == 0.05);
    const json& s = a["stats"];
    CHECK(s["boxes"] == 1234);
    CHECK(s["leaves"] == 900);
    CHECK(s["graph_boxes"] == 300);
    CHECK(s["bisector_boxes"] == 350);
    CHECK(s["max_depth"] == 11);
    CHECK(s["escalations"]["ball"] == 7);
    CHECK(s["escalations"]["exact"] == 2);
    CHECK(s["unresolved"] == 1);
    CHECK(s["time_s"]["subdivision"] == 0.125);
    CHECK(s["time_s"]["reconstruction"] == 0.0625);
    CHECK(s["time_s"]["total"] == 0.25);

    // time_s is the last member of stats: after it come only the three timings
    const std::string tail = text.substr(text.find("\"time_s\""));
    CHECK(tail == "\"time_s\": {\"subdivision\": 0.125, \"reconstruction\": 0.0625, "
                  "\"total\": 0.25}}}}\n");
}

TEST_CASE("GeoJSON: round trip, exact numbers, deterministic text", "[io][geojson]") {
    const Diagram d = sample_diagram();
    const std::string text = to_geojson(d);
    CHECK(to_geojson(d) == text); // twice the same bytes

    const Diagram back = from_geojson(text);
    CHECK(to_geojson(back) == text);
    REQUIRE(back.cells.size() == d.cells.size());
    CHECK(back.cells[1].polygons.empty());
    REQUIRE(back.cells[0].polygons.size() == 1);
    CHECK(back.cells[0].polygons[0].holes.size() == 1);
    CHECK(back.cells[2].polygons.size() == 2);
    CHECK(back.cells[3].polygons[0].outer.pts[3][0] == 1.0 / 3);
    CHECK(back.cells[3].polygons[0].outer.pts[4][0] == 1e-300);
    CHECK(back.vertices[3].certificate == Certificate::unresolved);
    CHECK(back.stats.unresolved == 1);
    CHECK(back.domain == d.domain);

    // Only the timings may differ between two runs: a second, equal diagram with other
    // timings gives the same text up to time_s.
    Diagram later = d;
    later.stats.time_subdivision = 3.5;
    later.stats.time_total = 1e-7;
    CHECK(to_geojson(later) != text);
    CHECK(without_times(to_geojson(later)) == without_times(text));

    // Random doubles of every magnitude come back bit for bit.
    auto rng = test_rng(1);
    Diagram r;
    r.domain = {-1, 1, -1, 1};
    Cell c;
    c.site = 0;
    std::vector<Point2> pts;
    for (int k = 0; k < 2000; ++k) {
        const double m = std::ldexp(double(rng() >> 11) * 0x1.0p-53, int(rng() % 2000) - 1000) *
                         ((rng() & 1) ? 1 : -1);
        const double u = std::bit_cast<double>(rng()); // any bit pattern
        pts.push_back({m, std::isfinite(u) ? u : 0.5});
    }
    pts.push_back(pts.front());
    c.polygons.push_back({Ring{pts}, {}});
    r.cells.push_back(c);
    const Diagram rb = from_geojson(to_geojson(r));
    const auto& got = rb.cells[0].polygons[0].outer.pts;
    REQUIRE(got.size() == pts.size());
    std::size_t bad = 0;
    for (std::size_t k = 0; k < pts.size(); ++k)
        for (int a = 0; a < 2; ++a) {
            const double want = pts[k][std::size_t(a)] == 0 ? 0.0 : pts[k][std::size_t(a)];
            if (!same_bits(got[k][std::size_t(a)], want)) {
                if (bad++ < 5)
                    UNSCOPED_INFO("point " << k << ": wrote " << want << " read "
                                           << got[k][std::size_t(a)]);
            }
        }
    CHECK(bad == 0);
}

TEST_CASE("GeoJSON: written in pieces of at most 1 MiB", "[io][geojson]") {
    const GridCase g = grid_case(120, {-2, 2, -2, 2}, 8); // about 10 MB of text
    std::string whole;
    std::size_t pieces = 0, largest = 0;
    write_geojson(g.diagram, [&](const char* p, std::size_t n) {
        ++pieces;
        largest = std::max(largest, n);
        whole.append(p, n);
    });
    CHECK(pieces > 5);
    CHECK(largest <= (std::size_t(1) << 20));
    CHECK(whole == to_geojson(g.diagram));
    const Diagram back = from_geojson(whole);
    CHECK(back.cells.size() == 14400);
    CHECK(back.edges.size() == g.diagram.edges.size());
    CHECK(to_geojson(back) == whole);
}

TEST_CASE("GeoJSON: -0 is written as 0, non-finite numbers are refused", "[io][geojson]") {
    Diagram d = sample_diagram();
    d.vertices[0].p = {-0.0, 0.5};
    const std::string t = to_geojson(d);
    CHECK(t.find("[-0,") == std::string::npos);
    CHECK(t.find("[0,0.5]") != std::string::npos);

    d.vertices[0].p = {std::numeric_limits<double>::quiet_NaN(), 0};
    CHECK_THROWS_AS(to_geojson(d), std::invalid_argument);
    d = sample_diagram();
    d.cells[0].polygons[0].outer.pts[1][1] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(to_geojson(d), std::invalid_argument);
}

TEST_CASE("GeoJSON: reading refuses malformed text with its place", "[io][geojson]") {
    const std::string good = to_geojson(sample_diagram());
    auto message = [](const std::string& text) {
        try {
            (void)from_geojson(text);
        } catch (const GeoJsonError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    CHECK_THAT(message("{\"type\": \"FeatureCollection\",\n \"features\": [}"),
               Catch::StartsWith("line 2, column"));
    CHECK_THAT(message(""), Catch::StartsWith("line 1, column 1"));
    CHECK_THAT(message(good.substr(0, good.size() / 2)), Catch::StartsWith("line "));
    CHECK_THAT(message("[1, 2]"), Catch::Contains("not a JSON object"));
    CHECK_THAT(message("{\"type\": \"FeatureCollection\", \"features\": []}"),
               Catch::Contains("algvor"));

    json j = json::parse(good);
    j["features"][0]["geometry"]["coordinates"][0][0].erase(0); // unclose a ring
    CHECK_THAT(message(j.dump()), Catch::StartsWith("features[0].geometry.coordinates[0][0]"));
    j = json::parse(good);
    j["features"][7]["properties"]["certificate"] = "hunch";
    CHECK_THAT(message(j.dump()), Catch::Contains("interval, ball, exact, unresolved"));
    j = json::parse(good);
    j["features"][4]["properties"]["sites"] = json::array({1, 2, 3});
    CHECK_THAT(message(j.dump()), Catch::StartsWith("features[4].properties.sites"));
    j = json::parse(good);
    j["algvor"]["stats"].erase("leaves");
    CHECK_THAT(message(j.dump()), Catch::Contains("leaves"));
}

TEST_CASE("GeoJSON: reading takes any JSON layout of the same content", "[io][geojson]") {
    const Diagram d = sample_diagram();
    const std::string text = to_geojson(d);
    // nlohmann's compact and indented dumps: other spacing, sorted member names (so the
    // coordinates come before the geometry's type, properties before geometry)
    for (int indent : {-1, 2}) {
        const std::string other = json::parse(text).dump(indent);
        CHECK(other != text);
        CHECK(to_geojson(from_geojson(other)) == text);
    }
    // unknown members are skipped, escapes decoded, altitudes ignored
    json j = json::parse(text);
    j["bbox"] = {-2, -2, 2, 2};
    j["features"][0]["id"] = "c\u00e9ll \"0\"\n";
    j["features"][0]["properties"]["note"] = {{"deep", {1, {2, {3, nullptr, true}}}}};
    j["features"][4]["geometry"]["coordinates"][0].push_back(9.5); // [x, y, z]
    const std::string extra = j.dump();
    CHECK(to_geojson(from_geojson(extra)) == text);
    std::string escaped = extra;
    escaped.replace(escaped.find("\"FeatureCollection\""), 19, "\"Feature\\u0043ollection\"");
    CHECK(from_geojson(escaped).cells.size() == 4);

    auto message = [](const std::string& t) {
        try {
            (void)from_geojson(t);
        } catch (const GeoJsonError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    CHECK_THAT(message(text + "x"), Catch::Contains("text after the JSON value"));
    CHECK_THAT(message(std::string(300, '[') + std::string(300, ']')),
               Catch::Contains("nested too deeply"));
    std::string big = text;
    big.replace(big.find("1234"), 4, "1e999");
    CHECK_THAT(message(big), Catch::Contains("beyond the range of doubles"));
    std::string lead0 = text;
    lead0.replace(lead0.find("1234"), 4, "01234");
    CHECK_THAT(message(lead0), Catch::StartsWith("line "));
    std::string esc = text;
    esc.replace(esc.find("\"cell\""), 6, "\"ce\\ql\"");
    CHECK_THAT(message(esc), Catch::Contains("invalid escape"));
    std::string geom = text;
    geom.replace(geom.find("[[[[-2,-2]"), 10, "[[[[\"a\",-2]");
    CHECK_THAT(message(geom), Catch::StartsWith("features[0].geometry.coordinates: "));
    std::string shape = text;
    shape.replace(shape.find("\"Point\""), 7, "\"LineString\"");
    CHECK_THAT(message(shape), Catch::Contains("not \"Point\" for a vertex"));
}

TEST_CASE("GeoJSON: a 10^5-cell diagram is written quickly", "[io][geojson][.perf]") {
    const GridCase g = grid_case(317, {-2, 2, -2, 2}, 12); // 100489 cells of 49 points
    const auto t0 = std::chrono::steady_clock::now();
    const std::string text = to_geojson(g.diagram);
    const auto t1 = std::chrono::steady_clock::now();
    const Diagram back = from_geojson(text);
    const auto t2 = std::chrono::steady_clock::now();
    WARN("to_geojson: " << std::chrono::duration<double>(t1 - t0).count() << " s for "
                        << text.size() / 1e6 << " MB; from_geojson: "
                        << std::chrono::duration<double>(t2 - t1).count() << " s");
    CHECK(back.cells.size() == g.diagram.cells.size());
}

// ---------------------------------------------------------------------------------------------
// Files

TEST_CASE("write_file_atomically: whole file or none", "[io][files]") {
    const fs::path dir =
        fs::temp_directory_path() / ("algvor-io-test-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto entries = [&] {
        std::set<std::string> names;
        for (const auto& e : fs::directory_iterator(dir))
            names.insert(e.path().filename());
        return names;
    };
    auto slurp = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };

    const fs::path out = dir / "out.geojson";
    write_file_atomically(out.string(), "first");
    CHECK(slurp(out) == "first");
    std::string big(3 << 20, 'x');
    write_file_atomically(out.string(), big); // replaces
    CHECK(slurp(out) == big);
    CHECK(entries() == std::set<std::string>{"out.geojson"}); // no temporary left
    CHECK(read_file(out.string()) == big);

    // a directory that does not exist: FileError naming the path, nothing created
    const fs::path missing = dir / "no-such-dir" / "out.geojson";
    try {
        write_file_atomically(missing.string(), "x");
        FAIL("no error");
    } catch (const FileError& e) {
        CHECK_THAT(e.what(), Catch::StartsWith(missing.string() + ": cannot write: "));
    }
    CHECK_FALSE(fs::exists(missing));
    CHECK_FALSE(fs::exists(missing.parent_path()));

    // the path is a directory: refused, the directory untouched, no temporary left
    fs::create_directory(dir / "adir");
    CHECK_THROWS_AS(write_file_atomically((dir / "adir").string(), "x"), FileError);
    CHECK(fs::is_directory(dir / "adir"));
    CHECK(entries() == std::set<std::string>{"adir", "out.geojson"});
    CHECK_THROWS_AS(read_file((dir / "nothing").string()), FileError);

    // made in pieces (the GeoJSON as it is written): the same bytes as the whole text; a
    // producer that fails half-way leaves the old file and no temporary
    const Diagram d = sample_diagram();
    write_file_atomically(out.string(), [&](const FileSink& sink) { write_geojson(d, sink); });
    CHECK(slurp(out) == to_geojson(d));
    CHECK_THROWS_AS(write_file_atomically(out.string(),
                                          [&](const FileSink& sink) {
                                              sink("partial", 7);
                                              throw std::runtime_error("producer failed");
                                          }),
                    std::runtime_error);
    CHECK(slurp(out) == to_geojson(d));
    CHECK(entries() == std::set<std::string>{"adir", "out.geojson"});
    const fs::path fresh = dir / "fresh.geojson";
    CHECK_THROWS_AS(
        write_file_atomically(fresh.string(), [&](const FileSink&) { throw std::bad_alloc(); }),
        std::bad_alloc);
    CHECK_FALSE(fs::exists(fresh));

    // a symbolic link stays a link, its target is replaced
    write_file_atomically((dir / "target").string(), "old");
    fs::create_symlink("target", dir / "link");
    write_file_atomically((dir / "link").string(), "new");
    CHECK(fs::is_symlink(dir / "link"));
    CHECK(slurp(dir / "target") == "new");
    fs::create_symlink("nowhere", dir / "dangling");
    CHECK_THROWS_AS(write_file_atomically((dir / "dangling").string(), "x"), FileError);
    CHECK_FALSE(fs::exists(dir / "nowhere"));
    for (const char* n : {"target", "link", "dangling"})
        fs::remove(dir / n);

    // what is not a regular file (a FIFO here; /dev/null alike) is written in place, never
    // replaced by a plain file
    const fs::path fifo = dir / "fifo";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    std::string got;
    std::thread reader([&] { got = slurp(fifo); });
    write_file_atomically(fifo.string(), [&](const FileSink& sink) {
        sink("through ", 8);
        sink("the fifo", 8);
    });
    reader.join();
    CHECK(got == "through the fifo");
    CHECK(fs::is_fifo(fifo));
    fs::remove(fifo);

    // a read-only directory (unless we are root, who may write anyway)
    if (::geteuid() != 0) {
        fs::create_directory(dir / "ro");
        fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
        CHECK_THROWS_AS(write_file_atomically((dir / "ro" / "f").string(), "x"), FileError);
        CHECK(fs::is_empty(dir / "ro"));
        fs::permissions(dir / "ro", fs::perms::owner_all);
    }
    fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// SVG

TEST_CASE("SVG: cells, edges, vertices, sites, boxes; neighbours differ", "[io][svg]") {
    GridCase g = grid_case(6);
    g.diagram.vertices[3].certificate = Certificate::unresolved;
    g.diagram.leaves = {{-2, 0, -2, 0, 1}, {0, 2, -2, 0, 2}, {-2, 0, 0, 2, 3}, {0, 2, 0, 2, 5}};
    const std::string a = to_svg(g.diagram, g.scene, {});
    CHECK(a == to_svg(g.diagram, g.scene, {})); // deterministic
    CHECK(a.rfind("<?xml", 0) == 0);
    CHECK(a.find("viewBox=\"0 0 840 840\"") != std::string::npos);
    CHECK(a.find("id=\"edges\"") != std::string::npos);
    CHECK(a.find("id=\"sites\"") != std::string::npos);
    CHECK(a.find("id=\"unresolved\" fill=\"#e00000\"") != std::string::npos);
    CHECK(a.find("id=\"boxes\"") == std::string::npos);
    std::size_t cells = 0;
    for (std::size_t k = a.find("<title>site "); k != std::string::npos;
         k = a.find("<title>site ", k + 1))
        ++cells;
    CHECK(cells == 36);
    const std::string b = to_svg(g.diagram, g.scene, {true, 800});
    CHECK(b.find("id=\"boxes\"") != std::string::npos);
    CHECK(b.find("#d62728") != std::string::npos); // the 4+ colour

    const std::vector<int> colour = cell_colours(g.diagram);
    for (const Edge& e : g.diagram.edges)
        CHECK(colour[std::size_t(e.sites[0])] != colour[std::size_t(e.sites[1])]);
    std::set<int> used(colour.begin(), colour.end());
    CHECK(used.size() >= 4); // spread over the palette
}

TEST_CASE("SVG: y axis points up", "[io][svg]") {
    Scene s;
    s.domain = {0, 1, 0, 1};
    s.sites.push_back(field_site("(x-0.5)^2+(y-0.1)^2", std::array<double, 2>{0.5, 0.1}));
    Diagram d;
    d.domain = s.domain;
    d.cells.push_back({0, {{rect(0, 1, 0, 1), {}}}, 1});
    const std::string svg = to_svg(d, s, {false, 1000});
    // margin 25 px; y = 0.1 is 900 px below the top of the domain: 925
    CHECK(svg.find(" 925h") != std::string::npos);
}

TEST_CASE("SVG: circles, ellipses and support curves drawn as their curves", "[io][svg]") {
    const Scene s = parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "circle", "c": [0.5, 0.5], "r": 0.25},
        {"type": "circle", "c": [1.5, 1.5], "r": 0},
        {"type": "ellipse", "c": [-1, 0.5], "a": 0.5, "b": 0.2, "angle": 0.7},
        {"type": "support", "c": [0.5, -1], "fourier": [0.4, 0.05, 0, 0.02, 0.03]},
        {"type": "implicit", "g": "x^2 + y^2 - (z + 0.1)^2"}]})");
    Diagram d;
    d.domain = s.domain;
    d.cells.push_back({0, {{rect(-2, 2, -2, 2), {}}}, 16});
    d.edges.push_back({{0, 2}, {{0, -2}, {0, 2}}});
    const std::string svg = to_svg(d, s, {false, 1000}); // 250 px a unit, margin 25
    const std::size_t g0 = svg.find("<g id=\"shapes\""), g1 = svg.find("</g>", g0);
    REQUIRE(g0 != std::string::npos);
    CHECK(g0 < svg.find("id=\"edges\"")); // under the edges
    const std::string group = svg.substr(g0, g1 - g0);
    CHECK(group.find("fill=\"none\"") != std::string::npos);
    // Only the circle with r > 0: centre (650, 400) px, radius 62.5 px.
    CHECK(group.find("<circle cx=\"650\" cy=\"400\" r=\"62.5\"/>") != std::string::npos);
    CHECK(std::count(group.begin(), group.end(), '<') == 3); // <g, one <circle, one <path

    // The polylines, back in the scene's coordinates, one per curve.
    const std::size_t d0 = group.find(" d=\"") + 4;
    std::vector<std::vector<std::array<double, 2>>> curves;
    std::istringstream in(group.substr(d0, group.find('"', d0) - d0));
    for (char c; in >> c;) {
        if (c == 'Z')
            continue;
        if (c == 'M')
            curves.emplace_back();
        else
            REQUIRE(c == 'L');
        double X = 0, Y = 0;
        REQUIRE(in >> X >> Y);
        curves.back().push_back({(X - 25) / 250 - 2, 2 - (Y - 25) / 250});
    }
    REQUIRE(curves.size() == 2); // the ellipse and the support curve; none for `implicit`
    const double tol = 1e-4;     // pixels are written to 1/100, i.e. 4e-5 here
    // The ellipse: every point on it, in the frame rotated by 0.7.
    for (const auto& p : curves[0]) {
        const double ux = p[0] + 1, uy = p[1] - 0.5;
        const double ex = std::cos(0.7) * ux + std::sin(0.7) * uy;
        const double ey = -std::sin(0.7) * ux + std::cos(0.7) * uy;
        CHECK(std::abs(std::hypot(ex / 0.5, ey / 0.2) - 1) < 5 * tol);
    }
    // The support curve: every point on the boundary of the convex set {q : n(t).(q - c) <=
    // h(t) for all t}, i.e. max_t n(t).(q - c) - h(t) = 0 (dense sampling of t); and the
    // polygon's area that of the set, (1/2) int (h^2 - h'^2) dt = pi (f0^2 + sum_k (1 - k^2)
    // (f(2k-1)^2 + f(2k)^2) / 2).
    const double f1 = 0.05, f3 = 0.02, f4 = 0.03;
    for (const auto& p : curves[1]) {
        double best = -1;
        for (int i = 0; i < 20000; ++i) {
            const double t = 6.283185307179586 * i / 20000;
            const double h = 0.4 + f1 * std::cos(t) + f3 * std::cos(2 * t) + f4 * std::sin(2 * t);
            best = std::max(best, std::cos(t) * (p[0] - 0.5) + std::sin(t) * (p[1] + 1) - h);
        }
        CHECK(std::abs(best) < tol);
    }
    double area = 0;
    const auto& c = curves[1];
    CHECK(c.size() > 300); // about every 2 pixels along 2 pi 0.4 units = 628 px
    for (std::size_t i = 0; i < c.size(); ++i) {
        const auto& p = c[i];
        const auto& q = c[(i + 1) % c.size()];
        area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
    }
    const double pi = 3.141592653589793;
    const double exact = pi * 0.4 * 0.4 - pi * 3 * (f3 * f3 + f4 * f4) / 2; // k = 1 adds 0
    CHECK(std::abs(area - exact) < 1e-3 * exact);

    // Without implicit sites, no group.
    GridCase g = grid_case(2);
    CHECK(to_svg(g.diagram, g.scene, {}).find("id=\"shapes\"") == std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Verify

TEST_CASE("verify: an exact 2 x 2 diagram has no wrong sample", "[io][verify]") {
    GridCase g = grid_case(2); // sites (+-1, +-1), cells the quadrants
    VerifyReport r = verify_diagram(g.scene, g.diagram, 4000, Catch::rngSeed());
    CHECK(r.wrong == 0);
    CHECK(r.counted + r.skipped == 4000);
    CHECK(r.counted > 3900);
    CHECK(r.skipped_tie == 0);
    CHECK(r.skipped_boundary > 0); // the 2 eps strips along x = 0 and y = 0 (~0.2 %)

    // the same seed gives the same report, another seed another draw
    const VerifyReport again = verify_diagram(g.scene, g.diagram, 4000, Catch::rngSeed());
    CHECK(again.skipped == r.skipped);
    CHECK(summary(r) == "wrong 0, counted " + std::to_string(r.counted) + ", skipped-as-ties " +
                            std::to_string(r.skipped_tie) + ", skipped-near-boundaries " +
                            std::to_string(r.skipped_boundary));
    CHECK(r.skipped_tie + r.skipped_boundary == r.skipped);
}

TEST_CASE("verify: swapped cells, gaps and overlaps are wrong", "[io][verify]") {
    GridCase g = grid_case(2);
    SECTION("two cells' site numbers swapped") {
        std::swap(g.diagram.cells[0].site, g.diagram.cells[1].site);
        const VerifyReport r = verify_diagram(g.scene, g.diagram, 4000, Catch::rngSeed());
        // about half of the samples fall in the two swapped quadrants
        CHECK(r.wrong > 1500);
        CHECK(r.wrong < 2500);
        REQUIRE_FALSE(r.first_wrong.empty());
        CHECK(r.first_wrong.size() <= 10);
        const WrongSample& w = r.first_wrong[0];
        REQUIRE(w.cells.size() == 1);
        CHECK(w.truth == (w.cells[0] == 0 ? 1 : 0));
        CHECK((w.p[1] < 0)); // the bottom row
    }
    SECTION("a cell missing: samples in no cell") {
        g.diagram.cells[3].polygons.clear();
        const VerifyReport r = verify_diagram(g.scene, g.diagram, 4000, Catch::rngSeed());
        CHECK(r.wrong > 700);
        REQUIRE_FALSE(r.first_wrong.empty());
        CHECK(r.first_wrong[0].cells.empty());
        CHECK(r.first_wrong[0].truth == -1);
    }
    SECTION("two cells overlapping") {
        g.diagram.cells[0].polygons[0].outer = rect(-2, 0.5, -2, 0);
        const VerifyReport r = verify_diagram(g.scene, g.diagram, 4000, Catch::rngSeed());
        CHECK(r.wrong > 150); // expected 4000 * 1 / 16 = 250
        bool in_two = false;
        for (const WrongSample& w : r.first_wrong)
            in_two |= w.cells.size() == 2;
        CHECK(in_two);
    }
    SECTION("a boundary off by 10 eps") {
        const double off = 10 * g.diagram.eps;
        g.diagram.cells[0].polygons[0].outer = rect(-2, off, -2, 0);
        g.diagram.cells[1].polygons[0].outer = rect(off, 2, -2, 0);
        const VerifyReport r = verify_diagram(g.scene, g.diagram, 20000, Catch::rngSeed());
        // expected 20000 * (8 eps * 2) / 16 = 20; none of them within 2 eps
        CHECK(r.wrong > 0);
        CHECK(r.wrong < 60);
    }
    SECTION("a diagram of another scene") {
        g.diagram.cells.pop_back();
        CHECK_THROWS_AS(verify_diagram(g.scene, g.diagram, 10, 1), VerifyError);
    }
}

TEST_CASE("verify: holes, pieces, duplicates, ties, curved fields", "[io][verify]") {
    Scene s;
    s.domain = {-2, 2, -2, 2};
    s.eps = 0.001;
    // lp4 sites at (+-1, +-1): by symmetry the cells are still the quadrants
    s.sites.push_back(field_site("(x+1)^4 + (y+1)^4"));
    s.sites.push_back(field_site("(x-1)^4 + (y+1)^4"));
    s.sites.push_back(field_site("(x+1)^4 + (y-1)^4"));
    s.sites.push_back(field_site("(x-1)^4 + (y-1)^4"));
    Diagram d = grid_case(2).diagram;

    SECTION("lp4 quadrants") {
        const VerifyReport r = verify_diagram(s, d, 4000, Catch::rngSeed());
        CHECK(r.wrong == 0);
        CHECK(r.counted > 3900);
    }
    SECTION("a duplicate site with an empty cell: its owner counts") {
        s.sites.push_back(field_site("(x-1)^4 + (y-1)^4"));
        s.duplicates.push_back({4, 3});
        d.cells.push_back({4, {}, 0});
        const VerifyReport r = verify_diagram(s, d, 4000, Catch::rngSeed());
        CHECK(r.wrong == 0);
        CHECK(r.skipped_tie == 0);
        // and giving the duplicate the cell instead is wrong
        std::swap(d.cells[3].site, d.cells[4].site);
        CHECK(verify_diagram(s, d, 4000, Catch::rngSeed()).wrong > 700);
    }
    SECTION("identical fields not marked as duplicates: ties, skipped") {
        s.sites.push_back(field_site("(x-1)^4 + (y-1)^4 + 0"));
        d.cells.push_back({4, {}, 0});
        const VerifyReport r = verify_diagram(s, d, 4000, Catch::rngSeed());
        CHECK(r.wrong == 0);
        CHECK(r.skipped_tie > 700);
        CHECK(r.arb_evaluations >= r.skipped_tie);
    }
    SECTION("a cell with a hole, filled by a second piece of another cell") {
        // Site 3's quadrant gets a square hole, which becomes a second piece of site 0's
        // cell: the cells still tile, and the samples in the square are wrong (truth 3).
        d.cells[3].polygons[0].holes.push_back(reversed(rect(1, 1.5, 1, 1.5)));
        d.cells[0].polygons.push_back({rect(1, 1.5, 1, 1.5), {}});
        const VerifyReport r = verify_diagram(s, d, 16000, Catch::rngSeed());
        // expected 16000 * 0.25 / 16 = 250
        CHECK(r.wrong > 150);
        CHECK(r.wrong < 350);
        for (const WrongSample& w : r.first_wrong) {
            CHECK(w.cells == std::vector<int>{0});
            CHECK(w.truth == 3);
        }
    }
}

TEST_CASE("verify: the argmin oracle agrees with brute force on many fields", "[io][verify]") {
    auto rng = test_rng(7);
    Scene s;
    s.domain = {-2, 2, -2, 2};
    s.eps = 0.001;
    auto u = [&](double lo, double hi) { return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53; };
    std::vector<std::vector<double>> params;
    for (int i = 0; i < 300; ++i) {
        // mixed: points, anisotropic, lp4, Moebius-like weights
        const double px = u(-2.2, 2.2), py = u(-2.2, 2.2);
        const int kind = int(rng() % 4);
        std::ostringstream f;
        f.precision(17);
        if (kind == 0)
            f << "(x - (" << px << "))^2 + (y - (" << py << "))^2";
        else if (kind == 1)
            f << u(0.5, 2) << "*(x - (" << px << "))^2 + (" << u(-0.3, 0.3) << ")*(x - (" << px
              << "))*(y - (" << py << ")) + " << u(0.5, 2) << "*(y - (" << py << "))^2";
        else if (kind == 2)
            f << "(x - (" << px << "))^4 + (y - (" << py << "))^4";
        else
            f << u(0.5, 2) << "*((x - (" << px << "))^2 + (y - (" << py << "))^2) - " << u(0, 0.01);
        s.sites.push_back(field_site(f.str()));
    }
    std::vector<Point2> pts;
    for (int k = 0; k < 600; ++k)
        pts.push_back({u(-2, 2), u(-2, 2)});
    const std::vector<int> got = true_argmin(s, pts);
    REQUIRE(got.size() == pts.size());
    int ties = 0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
        // brute force, exactly
        const Rational q[2] = {Rational::from_double(pts[k][0]), Rational::from_double(pts[k][1])};
        int best = 0;
        Rational bv = s.sites[0].field.evaluate(q);
        bool tie = false;
        for (std::size_t i = 1; i < s.sites.size(); ++i) {
            const Rational v = s.sites[i].field.evaluate(q);
            if (v < bv) {
                bv = v;
                best = int(i);
                tie = false;
            } else if (v == bv) {
                tie = true;
            }
        }
        if (tie) {
            ++ties;
            CHECK(got[k] == -1);
        } else {
            INFO("point " << k << " (" << pts[k][0] << ", " << pts[k][1] << ")");
            CHECK(got[k] == best);
        }
    }
    CHECK(ties == 0);
    CHECK_THROWS_AS(true_argmin(s, {{3, 0}}), std::invalid_argument);
}

TEST_CASE("verify: a 64 x 64 grid diagram", "[io][verify]") {
    const GridCase g = grid_case(64, {-2, 2, -2, 2}, 3);
    const VerifyReport r = verify_diagram(g.scene, g.diagram, 5000, Catch::rngSeed());
    CHECK(r.wrong == 0);
    CHECK(r.counted > 4000); // the 2 eps strips take 2 * 4 eps / (4 / 64) = 12.8 %
}

TEST_CASE("verify: 10^5 cells x 20000 samples", "[io][verify][.perf]") {
    const GridCase g = grid_case(317, {-2, 2, -2, 2}, 4);
    const auto t0 = std::chrono::steady_clock::now();
    const VerifyReport r = verify_diagram(g.scene, g.diagram, 20000, Catch::rngSeed());
    const auto t1 = std::chrono::steady_clock::now();
    WARN("verify, 100489 cells, 20000 samples: " << std::chrono::duration<double>(t1 - t0).count()
                                                 << " s; " << summary(r) << "; arb "
                                                 << r.arb_evaluations);
    CHECK(r.wrong == 0);
}
