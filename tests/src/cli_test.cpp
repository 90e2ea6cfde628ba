// Tests of the `algvor` command line through the real binary (ALGVOR_EXE): exit statuses,
// the one-line error messages for bad scenes and bad usage, and that no output file is left
// behind. The [pipeline] cases need the diagram computation and are compiled only when
// src/diagram/compute.cpp exists (ALGVOR_TEST_PIPELINE, set by tests/src/CMakeLists.txt).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#ifndef ALGVOR_EXE
#error "ALGVOR_EXE (the algvor binary) must be defined"
#endif

namespace fs = std::filesystem;

namespace {

/// A temporary directory for one test case, removed at the end.
struct TempDir {
    fs::path path;
    TempDir() {
        static int counter = 0;
        path = fs::temp_directory_path() /
               ("algvor-cli-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string file(const std::string& name, const std::string& content) const {
        const fs::path p = path / name;
        std::ofstream(p, std::ios::binary) << content;
        return p.string();
    }
    std::string at(const std::string& name) const { return (path / name).string(); }
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'')
            q += "'\\''";
        else
            q += c;
    }
    return q + "'";
}

struct Run {
    int status = -1;
    std::string out, err;
    std::vector<std::string> err_lines() const {
        std::vector<std::string> lines;
        std::istringstream ss(err);
        for (std::string l; std::getline(ss, l);)
            lines.push_back(l);
        return lines;
    }
};

/// Runs algvor with the arguments (each quoted for the shell), capturing both streams.
Run algvor(const TempDir& dir, const std::vector<std::string>& args) {
    std::string cmd = quote(ALGVOR_EXE);
    for (const std::string& a : args) {
        cmd += ' ';
        cmd += quote(a);
    }
    const std::string out = dir.at(".stdout"), err = dir.at(".stderr");
    cmd += " >";
    cmd += quote(out);
    cmd += " 2>";
    cmd += quote(err);
    cmd += " </dev/null";
    const int raw = std::system(cmd.c_str());
    Run r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
}

const std::string good_scene = R"({"domain": [-2, 2, -2, 2], "sites": [
  {"type": "point", "p": [0.5, 0.25]},
  {"type": "point", "p": [-0.75, 0.5]},
  {"type": "point", "p": [0.125, -1]}
]})";

std::string scene_with_site(const std::string& site) {
    return R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [0, 0]}, )" + site + "]}";
}

} // namespace

TEST_CASE("cli: the demonstration and --version still work", "[cli]") {
    TempDir dir;
    const Run demo = algvor(dir, {"demo"});
    CHECK(demo.status == 0);
    CHECK_FALSE(demo.out.empty());
    const Run v = algvor(dir, {"--version"});
    CHECK(v.status == 0);
    CHECK_THAT(v.out, Catch::StartsWith("algvor "));
    const Run h = algvor(dir, {"--help"});
    CHECK(h.status == 0);
    CHECK_THAT(h.out, Catch::Contains("algvor diagram SCENE.json"));
}

TEST_CASE("cli: bad scenes exit 2 with one line naming the file, and write nothing", "[cli]") {
    struct Case {
        const char* name;
        std::string text;
        const char* says; // a part of the message
    };
    const std::vector<Case> cases = {
        {"malformed JSON", R"({"domain": [-2, 2, -2, 2], "sites": [}])", "line 1, column"},
        {"empty file", "", "empty"},
        {"truncated file", good_scene.substr(0, good_scene.size() / 2), "line "},
        {"unknown type", scene_with_site(R"({"type": "hexagon", "p": [1, 1]})"), "sites[1]"},
        {"missing field", scene_with_site(R"({"type": "point"})"), "sites[1]"},
        {"wrong arity", scene_with_site(R"({"type": "point", "p": [1, 2, 3]})"), "sites[1]"},
        {"non-finite number", scene_with_site(R"({"type": "point", "p": [1e999, 0]})"), ""},
        {"M not positive definite",
         scene_with_site(R"({"type": "anisotropic", "p": [1, 1], "M": [[1, 2], [2, 1]]})"),
         "sites[1].M"},
        {"odd exponent", scene_with_site(R"({"type": "lp", "p": [1, 1], "exponent": 3})"),
         "sites[1]"},
        {"non-positive exponent", scene_with_site(R"({"type": "lp", "p": [1, 1], "exponent": 0})"),
         "sites[1]"},
        {"v <= 0", scene_with_site(R"({"type": "moebius", "p": [1, 1], "v": 0, "w": 1})"),
         "sites[1]"},
        {"unparsable polynomial", scene_with_site(R"({"type": "polynomial", "f": "x^2 + * y"})"),
         "sites[1]"},
        {"negative radius", scene_with_site(R"({"type": "circle", "c": [0, 0], "r": -1})"),
         "sites[1].r is negative"},
        {"b > a", scene_with_site(R"({"type": "ellipse", "c": [0, 0], "a": 0.1, "b": 0.2})"),
         "sites[1].b exceeds a"},
        {"b <= 0", scene_with_site(R"({"type": "ellipse", "c": [0, 0], "a": 0.1, "b": 0})"),
         "sites[1].b is not positive"},
        {"non-convex support",
         scene_with_site(R"({"type": "support", "c": [0, 0], "fourier": [1, 0, 0, 0.4, 0]})"),
         "sites[1].fourier does not define a convex curve"},
        {"unparsable g", scene_with_site(R"({"type": "implicit", "g": "x^2 + (z"})"), "sites[1].g"},
        {"empty domain", R"({"domain": [1, 1, -2, 2], "sites": [{"type": "point", "p": [0, 0]}]})",
         "domain"},
        {"no sites", R"({"domain": [-2, 2, -2, 2], "sites": []})", "sites"},
        {"not an object", "[1, 2, 3]", ""},
        {"negative eps",
         R"({"domain": [-2, 2, -2, 2], "eps": -1, "sites": [{"type": "point", "p": [0, 0]}]})",
         "eps"},
    };
    for (const Case& c : cases) {
        TempDir dir;
        const std::string scene = dir.file("scene.json", c.text);
        const std::string out = dir.at("out.geojson"), svg = dir.at("out.svg");
        INFO(c.name);
        const Run r = algvor(dir, {"diagram", scene, "-o", out, "--svg", svg});
        CHECK(r.status == 2);
        const auto lines = r.err_lines();
        INFO("stderr: " << r.err);
        REQUIRE(lines.size() == 1);
        CHECK_THAT(lines[0], Catch::StartsWith("algvor: error: " + scene + ": "));
        CHECK_THAT(lines[0], Catch::Contains(c.says));
        CHECK(r.out.empty());
        CHECK_FALSE(fs::exists(out));
        CHECK_FALSE(fs::exists(svg));
        CHECK(fs::directory_iterator(dir.path) != fs::directory_iterator()); // scene.json

        // verify refuses the same scene in the same way
        const std::string diag = dir.file("d.geojson", "{}");
        const Run v = algvor(dir, {"verify", scene, diag});
        CHECK(v.status == 2);
        REQUIRE(v.err_lines().size() == 1);
        CHECK_THAT(v.err_lines()[0], Catch::StartsWith("algvor: error: " + scene + ": "));
    }

    TempDir dir;
    const Run missing = algvor(dir, {"diagram", dir.at("nothing.json")});
    CHECK(missing.status == 2);
    REQUIRE(missing.err_lines().size() == 1);
    CHECK_THAT(missing.err_lines()[0],
               Catch::StartsWith("algvor: error: " + dir.at("nothing.json") + ": "));
}

TEST_CASE("cli: bad usage exits 2 with one line", "[cli]") {
    TempDir dir;
    const std::string scene = dir.file("scene.json", good_scene);
    const std::string out = dir.at("out.geojson");
    const std::vector<std::vector<std::string>> cases = {
        {},
        {"frobnicate"},
        {"diagram"},
        {"diagram", scene, scene},
        {"diagram", scene, "--eps"},
        {"diagram", scene, "--eps", "0", "-o", out},
        {"diagram", scene, "--eps", "-1e-3", "-o", out},
        {"diagram", scene, "--eps", "abc", "-o", out},
        {"diagram", scene, "--eps", "inf", "-o", out},
        {"diagram", scene, "--eps", "nan", "-o", out},
        {"diagram", scene, "--eps", "1e-3x", "-o", out},
        {"diagram", scene, "--max-box", "0", "-o", out},
        {"diagram", scene, "--threads", "0", "-o", out},
        {"diagram", scene, "--threads", "1.5", "-o", out},
        {"diagram", scene, "--threads", "-2", "-o", out},
        {"diagram", scene, "--frobnicate", "-o", out},
        {"diagram", scene, "--svg-boxes", "-o", out},
        {"diagram", scene, "-o", dir.at("no-such-dir/out.geojson")},
        {"diagram", scene, "-o", dir.path.string()},
        {"random", "--type", "point", "--n", "0", "--seed", "1", "-o", out},
        {"random", "--type", "point", "--n", "ten", "--seed", "1", "-o", out},
        {"random", "--type", "point", "--n", "10", "--seed", "-1", "-o", out},
        {"random", "--type", "hexagon", "--n", "10", "--seed", "1", "-o", out},
        {"random", "--type", "point", "--n", "10", "-o", out},
        {"random", "--type", "point", "--n", "10", "--seed", "1", "--domain", "1", "0", "0", "1",
         "-o", out},
        {"random", "--type", "point", "--n", "10", "--seed", "1", "--domain", "0", "1", "0"},
        {"verify", scene},
        {"verify", scene, dir.at("missing.geojson")},
        {"verify", scene, dir.file("bad.geojson", "{\"type\": ")},
        {"verify", scene, scene, "--samples", "0"},
    };
    for (const auto& args : cases) {
        std::string shown;
        for (const auto& a : args)
            shown += " " + a;
        INFO("algvor" << shown);
        const Run r = algvor(dir, args);
        CHECK(r.status == 2);
        INFO("stderr: " << r.err);
        if (!args.empty()) {
            REQUIRE(r.err_lines().size() == 1);
            CHECK_THAT(r.err_lines()[0], Catch::StartsWith("algvor: error: "));
        }
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("cli: random writes a scene, deterministically", "[cli]") {
    TempDir dir;
    const Run a = algvor(dir, {"random", "--type", "point", "--n", "20", "--seed", "7"});
    REQUIRE(a.status == 0);
    CHECK(a.err.empty());
    const auto j = nlohmann::json::parse(a.out);
    CHECK(j["sites"].size() == 20);
    const std::string out = dir.at("s.json");
    const Run b = algvor(dir, {"random", "--type", "point", "--n", "20", "--seed", "7", "-o", out});
    REQUIRE(b.status == 0);
    CHECK(b.out.empty());
    CHECK(slurp(out) == a.out);
    const Run c = algvor(dir, {"random", "--type", "point", "--n", "20", "--seed", "8", "--domain",
                               "0", "1", "0", "1"});
    REQUIRE(c.status == 0);
    CHECK(c.out != a.out);
    CHECK(nlohmann::json::parse(c.out)["domain"] == nlohmann::json::array({0, 1, 0, 1}));
}

#ifdef ALGVOR_TEST_PIPELINE

TEST_CASE("cli: diagram, then verify", "[cli][pipeline]") {
    TempDir dir;
    const std::string scene = dir.at("scene.json");
    REQUIRE(algvor(dir, {"random", "--type", "point", "--n", "30", "--seed", "3", "-o", scene})
                .status == 0);
    const std::string out = dir.at("d.geojson"), svg = dir.at("d.svg");
    const Run r = algvor(dir, {"diagram", scene, "-o", out, "--svg", svg, "--svg-boxes"});
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.empty());
    REQUIRE(r.err_lines().size() >= 1);
    CHECK_THAT(r.err_lines().back(), Catch::StartsWith("algvor: 30 sites, "));
    CHECK_THAT(r.err_lines().back(), Catch::Contains(" unresolved, "));
    const auto j = nlohmann::json::parse(slurp(out));
    CHECK(j["type"] == "FeatureCollection");
    CHECK(j["algvor"]["domain"] == nlohmann::json::array({-2, 2, -2, 2}));
    CHECK_THAT(slurp(svg), Catch::Contains("<svg"));
    CHECK_THAT(slurp(svg), Catch::Contains("id=\"boxes\""));

    const Run v = algvor(dir, {"verify", scene, out, "--samples", "3000"});
    INFO("verify stderr: " << v.err);
    CHECK(v.status == 0);
    CHECK_THAT(v.out, Catch::StartsWith("wrong 0, counted "));

    // to standard output, quietly; the same bytes up to the timings, for any thread count
    const Run s = algvor(dir, {"diagram", scene, "--quiet", "--threads", "2"});
    REQUIRE(s.status == 0);
    CHECK(s.err.empty());
    const std::string file = slurp(out);
    CHECK(s.out.substr(0, s.out.find("\"time_s\"")) == file.substr(0, file.find("\"time_s\"")));

    // a wrong diagram: swap two cells' site numbers
    auto wrong = nlohmann::json::parse(file);
    auto& f = wrong["features"];
    std::swap(f[0]["properties"]["site"], f[1]["properties"]["site"]);
    const std::string bad = dir.file("bad.geojson", wrong.dump());
    const Run w = algvor(dir, {"verify", scene, bad, "--samples", "3000"});
    CHECK(w.status == 1);
    CHECK_THAT(w.out, Catch::StartsWith("wrong "));
    CHECK_FALSE(w.out.rfind("wrong 0,", 0) == 0);
    CHECK_THAT(w.err, Catch::Contains("algvor: wrong sample at ("));
}

TEST_CASE("cli: verify checks diagrams of implicit scenes", "[cli][pipeline]") {
    // circles, an ellipse and a support curve: the verifier's oracle computes their distances
    // from the scene's numbers (src/io/verify.hpp)
    TempDir dir;
    const std::string scene = dir.file("scene.json", R"({"domain": [-2, 2, -2, 2], "sites": [
      {"type": "circle", "c": [-1, -1], "r": 0.3},
      {"type": "circle", "c": [1, -1], "r": 0.1},
      {"type": "ellipse", "c": [-1, 1], "a": 0.4, "b": 0.2, "angle": 0.5},
      {"type": "support", "c": [1, 1], "fourier": [0.3, 0, 0, 0.03, 0.02]}]})");
    const std::string out = dir.at("d.geojson");
    const Run r = algvor(dir, {"diagram", scene, "-o", out, "--quiet"});
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    const Run v = algvor(dir, {"verify", scene, out, "--samples", "3000"});
    INFO("verify stderr: " << v.err);
    CHECK(v.status == 0);
    CHECK_THAT(v.out, Catch::StartsWith("wrong 0, counted "));

    // the ellipse's and the support curve's cells swapped: wrong samples, exit 1
    auto wrong = nlohmann::json::parse(slurp(out));
    std::swap(wrong["features"][2]["properties"]["site"],
              wrong["features"][3]["properties"]["site"]);
    const Run w =
        algvor(dir, {"verify", scene, dir.file("bad.geojson", wrong.dump()), "--samples", "3000"});
    CHECK(w.status == 1);
    CHECK_THAT(w.err, Catch::Contains("algvor: wrong sample at ("));

    // the diagram of another scene (three sites): exit 2, one line naming the diagram
    const std::string other = dir.file("other.json", R"({"domain": [-2, 2, -2, 2], "sites": [
      {"type": "circle", "c": [-1, -1], "r": 0.3},
      {"type": "circle", "c": [1, -1], "r": 0.1},
      {"type": "implicit", "g": "z^2 - x^2 - y^2"}]})");
    const std::string od = dir.at("o.geojson");
    REQUIRE(algvor(dir, {"diagram", other, "-o", od, "--quiet"}).status == 0);
    const Run m = algvor(dir, {"verify", scene, od});
    CHECK(m.status == 2);
    REQUIRE(m.err_lines().size() == 1);
    CHECK_THAT(m.err_lines()[0], Catch::StartsWith("algvor: error: " + od + ": "));
    CHECK(m.out.empty());
}

TEST_CASE("cli: --no-escalation leaves to doubles what they cannot prove; listed on stderr",
          "[cli][pipeline]") {
    // A 4 x 4 grid of points: its 9 vertices are four-site ones on the split lines, which the
    // double level cannot prove (the exact rung does: pipeline.degenerate_test). Without the
    // ladder they are `unresolved`, each listed on standard error and counted in the stats.
    TempDir dir;
    std::string sites;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            sites += std::string(sites.empty() ? "" : ", ") + R"({"type": "point", "p": [)" +
                     std::to_string(i) + ", " + std::to_string(j) + "]}";
    const std::string scene = dir.file(
        "grid.json",
        R"({"domain": [-0.5, 3.5, -0.5, 3.5], "eps": 0.01, "max_box": 0.5, "sites": [)" + sites +
            "]}");
    auto listed = [](const Run& r) {
        long n = 0;
        for (const std::string& l : r.err_lines())
            n += l.rfind("algvor: unresolved vertex at (", 0) == 0;
        return n;
    };
    auto unresolved = [](const nlohmann::json& j) {
        long n = 0;
        for (const auto& f : j["features"])
            n += f["properties"]["kind"] == "vertex" &&
                 f["properties"]["certificate"] == "unresolved";
        return n;
    };
    const std::string on = dir.at("on.geojson"), off = dir.at("off.geojson");
    const Run a = algvor(dir, {"diagram", scene, "-o", on});
    const Run b = algvor(dir, {"diagram", scene, "-o", off, "--no-escalation"});
    INFO("stderr: " << a.err << "\n--no-escalation stderr: " << b.err);
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    const auto ja = nlohmann::json::parse(slurp(on)), jb = nlohmann::json::parse(slurp(off));
    CHECK(ja["algvor"]["stats"]["unresolved"] == 0);
    CHECK(listed(a) == 0);
    CHECK(ja["algvor"]["stats"]["escalations"]["exact"].get<long>() > 0);
    const long n = unresolved(jb);
    CHECK(n > 0);
    CHECK(jb["algvor"]["stats"]["unresolved"] == n);
    CHECK(listed(b) == n);
    CHECK(jb["algvor"]["stats"]["escalations"]["ball"] == 0);
    CHECK(jb["algvor"]["stats"]["escalations"]["exact"] == 0);
    // No cell is lost either way.
    CHECK(algvor(dir, {"verify", scene, off, "--samples", "3000"}).status == 0);
}

TEST_CASE("cli: duplicate sites are warned about", "[cli][pipeline]") {
    TempDir dir;
    const std::string scene = dir.file("scene.json", R"({"domain": [-2, 2, -2, 2], "sites": [
      {"type": "point", "p": [0.5, 0.25]},
      {"type": "point", "p": [-0.75, 0.5]},
      {"type": "point", "p": [0.5, 0.25]}]})");
    const Run r = algvor(dir, {"diagram", scene, "-o", dir.at("d.geojson")});
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.err, Catch::Contains("algvor: warning: sites[2] is identical to sites[0]; "
                                      "sites[0] owns the cell"));
}

/// Four points (0.1, 0.2), (0.7, -0.3), (-0.5, 0.6), (0.2, -0.8) scaled by s, in [-s, s]^2.
std::string scaled_points(const std::string& s, const std::string& extra = "") {
    std::string sites;
    for (const char* p : {"0.1, 0.2", "0.7, -0.3", "-0.5, 0.6", "0.2, -0.8"}) {
        std::string xy = p;
        const auto comma = xy.find(',');
        sites += std::string(sites.empty() ? "" : ", ") + R"({"type": "point", "p": [)" +
                 xy.substr(0, comma) + "e" + s + "," + xy.substr(comma + 1) + "e" + s + "]}";
    }
    return R"({"domain": [-1e)" + s + ", 1e" + s + ", -1e" + s + ", 1e" + s + "]" + extra +
           R"(, "sites": [)" + sites + "]}";
}

TEST_CASE("cli: scenes beyond the range of doubles are refused, not wrong, hung or crashed",
          "[cli][pipeline]") {
    // Found by QA (2026-12-18, third sweep), each through the real binary: before, the scene
    // in [-1e-160, 1e-160]^2 gave a diagram with 612 of 20000 samples in the wrong cell, the
    // one in [-1e160, 1e160]^2 and the 1e999 coefficient exit 1 (internal error), the l_8
    // scene, eps 1e-300 and the denormal domain ran without end, the nested polynomial
    // crashed (stack overflow). A scene accepted must be right: verify finds no wrong sample.
    struct Case {
        const char* name;
        std::string text;
        const char* says;
    };
    const std::string lp8_tiny = R"({"domain": [-1e-40, 1e-40, -1e-40, 1e-40], "sites": [
      {"type": "lp", "p": [1e-41, 2e-41], "exponent": 8},
      {"type": "lp", "p": [7e-41, -3e-41], "exponent": 8},
      {"type": "lp", "p": [-5e-41, 6e-41], "exponent": 8}]})";
    const std::string three = R"({"type": "point", "p": [0, 0]}, {"type": "point", "p": [0.3, 0.1]},
      {"type": "point", "p": [-0.5, 0.7]})";
    const std::vector<Case> cases = {
        {"points in [-1e-160, 1e-160]^2", scaled_points("-160"),
         "sites[0]: its distance field is too small for double computations"},
        {"points in [-1e160, 1e160]^2", scaled_points("160"),
         "sites[0]: its distance field is too large for double computations"},
        {"l_8 in [-1e-40, 1e-40]^2", lp8_tiny, "sites[0]: its distance field is too small"},
        {"a point at 1e160", R"({"domain": [-2, 2, -2, 2], "sites": [)" + three +
             R"(, {"type": "point", "p": [1e160, 0]}]})",
         "sites[3]: its distance field is too large"},
        {"a polynomial coefficient 1e999",
         scene_with_site(R"({"type": "polynomial", "f": "x^2 + y^2 + 1e999"})"),
         "sites[1]: its distance field is too large"},
        {"a denormal domain", R"({"domain": [0, 5e-324, 0, 5e-324], "sites": [
           {"type": "point", "p": [0, 0]}, {"type": "point", "p": [5e-324, 5e-324]}]})",
         "sites[0]: its distance field is too small"},
        {"eps 1e-300", R"({"domain": [-2, 2, -2, 2], "eps": 1e-300, "sites": [)" + three + "]}",
         "eps 1e-300 is below the resolution of doubles on the domain"},
        {"parentheses nested 20000 deep",
         scene_with_site(R"({"type": "polynomial", "f": ")" + std::string(20000, '(') + "x" +
                         std::string(20000, ')') + "\"}"),
         "sites[1].f: nested deeper than 256 levels"},
    };
    for (const Case& c : cases) {
        TempDir dir;
        INFO(c.name);
        const std::string scene = dir.file("scene.json", c.text);
        const std::string out = dir.at("out.geojson");
        const Run r = algvor(dir, {"diagram", scene, "-o", out, "--quiet"});
        INFO("stderr: " << r.err);
        if (r.status == 0) { // accepted: then it must be right
            const Run v = algvor(dir, {"verify", scene, out, "--samples", "4000"});
            CHECK_THAT(v.out, Catch::StartsWith("wrong 0, "));
        }
        CHECK(r.status == 2);
        const auto lines = r.err_lines();
        REQUIRE(lines.size() == 1);
        CHECK_THAT(lines[0], Catch::StartsWith("algvor: error: " + scene + ": "));
        CHECK_THAT(lines[0], Catch::Contains(c.says));
        CHECK_FALSE(fs::exists(out));
    }

    // --eps below the resolution, on a good scene
    TempDir dir;
    const std::string good = dir.file("good.json", good_scene);
    const Run e = algvor(dir, {"diagram", good, "--eps", "1e-20", "-o", dir.at("o.geojson")});
    CHECK(e.status == 2);
    REQUIRE(e.err_lines().size() == 1);
    CHECK_THAT(e.err_lines()[0],
               Catch::StartsWith("algvor: error: " + good + ": --eps 1e-20 is below the resolution"));
    CHECK_FALSE(fs::exists(dir.at("o.geojson")));

    // just inside the limits: computed, and right
    for (const char* s : {"-150", "150"}) {
        INFO("points in [-1e" << s << ", 1e" << s << "]^2");
        const std::string scene = dir.file(std::string("in") + s + ".json", scaled_points(s));
        const std::string out = dir.at(std::string("in") + s + ".geojson");
        const Run r = algvor(dir, {"diagram", scene, "-o", out, "--quiet"});
        INFO("stderr: " << r.err);
        REQUIRE(r.status == 0);
        const Run v = algvor(dir, {"verify", scene, out, "--samples", "4000"});
        CHECK(v.status == 0);
        CHECK_THAT(v.out, Catch::StartsWith("wrong 0, "));
    }
}

#endif
