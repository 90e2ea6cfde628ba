// The `algvor` command line (FORMATS.md, "Command line").
//
//   algvor diagram SCENE.json [-o OUT.geojson] [--svg OUT.svg] [--svg-boxes] [--eps E]
//                  [--max-box S] [--threads N] [--paper] [--no-escalation] [--quiet]
//   algvor random --type T --n N --seed S [--domain XMIN XMAX YMIN YMAX] [-o OUT.json]
//   algvor verify SCENE.json DIAGRAM.geojson [--samples K] [--seed S]
//   algvor demo | --version | --help
//
// Exit status: 0 done (verify: no wrong sample), 2 bad input or usage, 1 internal failure
// (verify: some sample in the wrong cell). Errors are one line on standard error,
// "algvor: error: FILE: PLACE: what is wrong" for bad input files. Output files are written
// whole or not at all (io/files.hpp), and an output path whose directory does not exist is
// refused before any work. --quiet silences the summary and the list of unresolved vertices,
// not warnings.
#include "src/cli/demo.hpp"
#include "src/diagram/compute.hpp"
#include "src/io/files.hpp"
#include "src/io/geojson.hpp"
#include "src/io/svg.hpp"
#include "src/io/verify.hpp"
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

const char* const usage_text =
    "usage: algvor diagram SCENE.json [-o OUT.geojson] [--svg OUT.svg] [--svg-boxes]\n"
    "                      [--eps E] [--max-box S] [--threads N] [--paper]\n"
    "                      [--no-escalation] [--quiet]\n"
    "       algvor random --type T --n N --seed S [--domain XMIN XMAX YMIN YMAX] [-o OUT]\n"
    "       algvor verify SCENE.json DIAGRAM.geojson [--samples K] [--seed S]\n"
    "       algvor demo        certified bounds, splits and root isolation on a box\n"
    "       algvor --version\n"
    "Exit status: 0 done, 2 bad input or usage, 1 internal failure (verify: wrong samples).\n";

/// Bad usage or bad input: exit 2 with one line "algvor: error: <message>".
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// Numbers on the command line: the whole text must be the number.

double positive_finite(const std::string& opt, const std::string& text) {
    double v = 0;
    const char* end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v) || !(v > 0))
        throw UsageError(opt + ": '" + text + "' is not a positive finite number");
    return v;
}

double finite(const std::string& opt, const std::string& text) {
    double v = 0;
    const char* end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
        throw UsageError(opt + ": '" + text + "' is not a finite number");
    return v;
}

long integer_at_least(const std::string& opt, const std::string& text, long least) {
    long v = 0;
    const char* end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || v < least)
        throw UsageError(opt + ": '" + text + "' is not an integer >= " + std::to_string(least));
    return v;
}

std::uint64_t seed_value(const std::string& opt, const std::string& text) {
    std::uint64_t v = 0;
    const char* end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end)
        throw UsageError(opt + ": '" + text + "' is not an integer in [0, 2^64)");
    return v;
}

/// The arguments after the command, consumed left to right.
class Args {
  public:
    Args(int argc, char** argv, int first) : args_(argv + first, argv + argc) {}
    bool done() const { return i_ >= args_.size(); }
    std::string next() { return args_[i_++]; }
    std::string value(const std::string& opt) {
        if (done())
            throw UsageError(opt + " needs a value");
        return next();
    }

  private:
    std::vector<std::string> args_;
    std::size_t i_ = 0;
};

std::string dir_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos)
        return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

/// Refuses, before any work, an output path that cannot be written: its directory missing,
/// or the path naming a directory.
void check_output_path(const std::string& path) {
    if (path.empty())
        throw UsageError("an output file name is empty");
    struct stat st {};
    const std::string dir = dir_of(path);
    if (::stat(dir.c_str(), &st) != 0)
        throw UsageError(path + ": cannot write: " + std::strerror(errno));
    if (!S_ISDIR(st.st_mode))
        throw UsageError(path + ": cannot write: " + std::strerror(ENOTDIR));
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw UsageError(path + ": cannot write: " + std::strerror(EISDIR));
}

void stdout_sink(const char* data, std::size_t size) {
    if (std::fwrite(data, 1, size, stdout) != size)
        throw std::runtime_error(std::string("cannot write standard output: ") +
                                 std::strerror(errno));
}

/// Writes what `produce` makes to the file (atomically) or to standard output.
void write_output(const std::optional<std::string>& path,
                  const std::function<void(const algvor::FileSink&)>& produce) {
    if (path) {
        algvor::write_file_atomically(*path, produce);
        return;
    }
    produce(stdout_sink);
    if (std::fflush(stdout) != 0)
        throw std::runtime_error(std::string("cannot write standard output: ") +
                                 std::strerror(errno));
}

std::string fmt_point(const algvor::Point2& p) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.17g, %.17g)", p[0], p[1]);
    return buf;
}

void warn_duplicates(const algvor::Scene& scene) {
    for (const auto& [dup, owner] : scene.duplicates)
        std::cerr << "algvor: warning: sites[" << dup << "] is identical to sites[" << owner
                  << "]; sites[" << owner << "] owns the cell\n";
}

// A diagram computed in coordinates relative to `origin` (run_diagram: domain_origin), moved
// back. Each coordinate q' + o is rounded to the nearest double, an error of at most 2^-53 M
// (M the domain's largest |coordinate|) per coordinate: the computation ran with eps shrunk by
// 2^-51 M (shrunk_eps; check_eps keeps eps >= 2^-48 M, so by at most 1/8 of it), which keeps
// the stated precision (within eps of the true bisector and vertices). Consecutive points that
// the rounding makes equal are merged (rings stay closed; an edge keeps at least two points).
// The domain and eps reported are the scene's.
double shrunk_eps(const std::array<double, 4>& domain, double eps) {
    double big = 0;
    for (double v : domain)
        big = std::max(big, std::fabs(v));
    return eps - std::ldexp(big, -51);
}

void move_back(algvor::Diagram& d, const std::array<double, 2>& origin,
               const std::array<double, 4>& domain, double eps) {
    auto move = [&](std::vector<algvor::Point2>& pts, std::size_t keep) {
        std::size_t w = 0;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const algvor::Point2 p{pts[i][0] + origin[0], pts[i][1] + origin[1]};
            if (w > 0 && pts[w - 1] == p && w + (pts.size() - i - 1) >= keep)
                continue;
            pts[w++] = p;
        }
        pts.resize(w);
    };
    for (algvor::Cell& c : d.cells)
        for (algvor::Polygon& pg : c.polygons) {
            move(pg.outer.pts, 4);
            for (algvor::Ring& h : pg.holes)
                move(h.pts, 4);
        }
    for (algvor::Edge& e : d.edges)
        move(e.pts, 2);
    for (algvor::Vertex& v : d.vertices)
        v.p = {v.p[0] + origin[0], v.p[1] + origin[1]};
    for (algvor::LeafBox& b : d.leaves) {
        b.x0 += origin[0];
        b.x1 += origin[0];
        b.y0 += origin[1];
        b.y1 += origin[1];
    }
    d.domain = domain;
    d.eps = eps;
}

// ---------------------------------------------------------------------------------------------
// Commands.

int run_diagram(Args& a) {
    std::optional<std::string> scene_path, out, svg;
    bool svg_boxes = false, quiet = false;
    algvor::DiagramOptions opt;
    while (!a.done()) {
        const std::string s = a.next();
        if (s == "-o")
            out = a.value(s);
        else if (s == "--svg")
            svg = a.value(s);
        else if (s == "--svg-boxes")
            svg_boxes = true;
        else if (s == "--eps")
            opt.eps = positive_finite(s, a.value(s));
        else if (s == "--max-box")
            opt.max_box = positive_finite(s, a.value(s));
        else if (s == "--threads")
            opt.threads = int(std::min(integer_at_least(s, a.value(s), 1), 4096L));
        else if (s == "--paper")
            opt.paper = true;
        else if (s == "--no-escalation") // doubles only: for measuring what the ladder costs
            opt.escalate = false;
        else if (s == "--quiet")
            quiet = true;
        else if (s.size() > 1 && s[0] == '-')
            throw UsageError("diagram: unknown option " + s);
        else if (scene_path)
            throw UsageError("diagram: more than one scene file (" + *scene_path + ", " + s + ")");
        else
            scene_path = s;
    }
    if (!scene_path)
        throw UsageError("diagram: no scene file given");
    if (svg_boxes && !svg)
        throw UsageError("diagram: --svg-boxes needs --svg OUT.svg");
    if (out)
        check_output_path(*out);
    if (svg)
        check_output_path(*svg);
    opt.keep_leaves = svg_boxes;

    const auto t0 = std::chrono::steady_clock::now();
    const algvor::Scene scene = algvor::load_scene(*scene_path);
    // A domain far from 0 is computed in coordinates relative to its nearer end (exact:
    // domain_origin, translated_scene), the diagram moved back at the end.
    const std::array<double, 2> origin = algvor::domain_origin(scene.domain);
    const bool moved = origin[0] != 0 || origin[1] != 0;
    const algvor::Scene work = moved ? algvor::translated_scene(scene, origin) : algvor::Scene{};
    algvor::DiagramOptions work_opt = opt;
    try {
        algvor::check_double_range(moved ? work : scene, opt.eps);
        if (moved) {
            // The resolution of the output's coordinates is the original domain's.
            const double eps = opt.eps ? *opt.eps : scene.eps;
            algvor::check_eps(scene.domain, eps,
                              opt.eps ? "--eps"
                              : scene.eps_given
                                  ? "eps"
                                  : "eps (by default L/4000, L the domain's longer side)");
            work_opt.eps = shrunk_eps(scene.domain, eps);
        }
    } catch (const algvor::SceneError& e) {
        throw algvor::SceneError(*scene_path + ": " + e.what());
    }
    warn_duplicates(scene);
    algvor::Diagram d = algvor::compute_diagram(moved ? work : scene, work_opt);
    if (moved)
        move_back(d, origin, scene.domain, opt.eps ? *opt.eps : scene.eps);

    // The GeoJSON goes out as it is made (a 10^6-cell diagram's text need not fit in memory).
    write_output(out, [&](const algvor::FileSink& sink) { algvor::write_geojson(d, sink); });
    if (svg) {
        algvor::SvgOptions so;
        so.boxes = svg_boxes;
        algvor::write_file_atomically(*svg, algvor::to_svg(d, scene, so));
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Not silenced by --quiet: part of the diagram is missing.
    if (d.stats.unmeshed_leaves > 0) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "algvor: warning: %ld leaves could not be meshed (a known defect): area %.3g "
                      "is missing from the cells\n",
                      d.stats.unmeshed_leaves, d.stats.unmeshed_area);
        std::cerr << buf;
    }
    if (!quiet) {
        for (const algvor::Vertex& v : d.vertices) {
            if (v.certificate != algvor::Certificate::unresolved)
                continue;
            std::cerr << "algvor: unresolved vertex at " << fmt_point(v.p) << ": sites";
            for (int s : v.sites)
                std::cerr << ' ' << s;
            std::cerr << '\n';
        }
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.3f s", seconds);
        std::cerr << "algvor: " << scene.sites.size() << " sites, " << d.stats.leaves << " leaves, "
                  << d.stats.graph_boxes << " graph_boxes, " << d.vertices.size() << " vertices, "
                  << d.stats.unresolved << " unresolved, " << buf << '\n';
    }
    return 0;
}

int run_random(Args& a) {
    std::optional<std::string> type, out;
    std::optional<long> n;
    std::optional<std::uint64_t> seed;
    std::array<double, 4> domain{-2, 2, -2, 2};
    while (!a.done()) {
        const std::string s = a.next();
        if (s == "--type")
            type = a.value(s);
        else if (s == "--n")
            n = integer_at_least(s, a.value(s), 1);
        else if (s == "--seed")
            seed = seed_value(s, a.value(s));
        else if (s == "--domain")
            for (double& v : domain)
                v = finite(s, a.value(s));
        else if (s == "-o")
            out = a.value(s);
        else
            throw UsageError("random: unknown option or argument " + s);
    }
    if (!type)
        throw UsageError("random: --type T is required");
    if (!n)
        throw UsageError("random: --n N is required");
    if (!seed)
        throw UsageError("random: --seed S is required");
    if (!(domain[0] < domain[1] && domain[2] < domain[3]))
        throw UsageError("--domain: empty (XMIN < XMAX and YMIN < YMAX are required)");
    if (out)
        check_output_path(*out);
    std::string text;
    try {
        text = algvor::random_scene_json(*type, *n, *seed, domain);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("random: ") + e.what());
    }
    write_output(out, [&](const algvor::FileSink& sink) { sink(text.data(), text.size()); });
    return 0;
}

int run_verify(Args& a) {
    std::vector<std::string> files;
    long samples = 20000;
    std::uint64_t seed = 1;
    while (!a.done()) {
        const std::string s = a.next();
        if (s == "--samples")
            samples = integer_at_least(s, a.value(s), 1);
        else if (s == "--seed")
            seed = seed_value(s, a.value(s));
        else if (s.size() > 1 && s[0] == '-')
            throw UsageError("verify: unknown option " + s);
        else
            files.push_back(s);
    }
    if (files.size() != 2)
        throw UsageError("verify: give SCENE.json and DIAGRAM.geojson");
    const algvor::Scene scene = algvor::load_scene(files[0]);
    algvor::Diagram d;
    try {
        d = algvor::from_geojson(algvor::read_file(files[1]));
    } catch (const algvor::GeoJsonError& e) {
        throw UsageError(files[1] + ": " + e.what());
    }
    algvor::VerifyReport r;
    try {
        r = algvor::verify_diagram(scene, d, samples, seed);
    } catch (const algvor::VerifyError& e) {
        throw UsageError(files[1] + ": " + e.what());
    }
    for (const algvor::WrongSample& w : r.first_wrong) {
        std::cerr << "algvor: wrong sample at " << fmt_point(w.p) << ": ";
        if (w.cells.empty())
            std::cerr << "in no cell";
        else {
            std::cerr << "in the cell" << (w.cells.size() > 1 ? "s of sites" : " of site");
            for (int c : w.cells)
                std::cerr << ' ' << c;
        }
        if (w.truth >= 0)
            std::cerr << ", nearest site " << w.truth;
        std::cerr << '\n';
    }
    std::cout << algvor::summary(r) << '\n' << std::flush;
    return r.wrong == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::cerr << usage_text;
        return 2;
    }
    const std::string cmd = argv[1];
    try {
        if (cmd == "demo" && argc == 2)
            return algvor::cli::run_demo(std::cout);
        if (cmd == "--version" && argc == 2) {
            std::cout << "algvor " << ALGVOR_VERSION << "\n";
            return 0;
        }
        if (cmd == "-h" || cmd == "--help" || cmd == "help") {
            std::cout << usage_text;
            return 0;
        }
        for (int i = 2; i < argc; ++i)
            if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
                std::cout << usage_text;
                return 0;
            }
        Args args(argc, argv, 2);
        if (cmd == "diagram")
            return run_diagram(args);
        if (cmd == "random")
            return run_random(args);
        if (cmd == "verify")
            return run_verify(args);
        throw UsageError("unknown command or arguments: " + cmd + " (see algvor --help)");
    } catch (const UsageError& e) {
        std::cerr << "algvor: error: " << e.what() << "\n";
        return 2;
    } catch (const algvor::SceneError& e) {
        std::cerr << "algvor: error: " << e.what() << "\n";
        return 2;
    } catch (const algvor::FileError& e) {
        std::cerr << "algvor: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "algvor: internal error: " << e.what() << "\n";
        return 1;
    }
}
