#include "experiments/harness.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <csignal>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace algvor::experiments {

namespace {

std::string proc_field(const char* file, const std::string& key) {
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) {
            const std::size_t at = line.find(':');
            std::string v = at == std::string::npos ? line : line.substr(at + 1);
            v.erase(0, v.find_first_not_of(" \t"));
            return v;
        }
    return "unknown";
}

} // namespace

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

// jemalloc's control interface, where the program runs on it (CMake: ALGVOR_ALLOCATOR).
extern "C" int mallctl(const char* name, void* old, std::size_t* old_len, void* value,
                       std::size_t len) __attribute__((weak));

namespace {
std::string proc_first_line(const char* file) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    return line;
}

// Read from the running allocator, not from the build's settings: jemalloc ignores a
// `malloc_conf` it cannot parse, and runs on 4 KB pages where the kernel has no huge pages.
std::string allocator_description() {
    if (mallctl == nullptr)
        return "system malloc";
    const char *version = nullptr, *thp = nullptr;
    std::size_t len = sizeof(const char*);
    if (mallctl("version", &version, &len, nullptr, 0) != 0 || version == nullptr)
        version = "?";
    len = sizeof(const char*);
    if (mallctl("opt.thp", &thp, &len, nullptr, 0) != 0 || thp == nullptr)
        thp = "?";
    const std::string kernel = proc_first_line("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string v = version;
    v = v.substr(0, v.find('-')); // 5.3.0-0-g54eaed1d...: the release
    return "jemalloc " + v + ", thp " + std::string(thp) +
           " (kernel: " + (kernel.empty() ? "?" : kernel) + ")";
}
} // namespace

Machine machine() {
    Machine m;
    m.cpu = proc_field("/proc/cpuinfo", "model name");
    m.cores = std::thread::hardware_concurrency();
    m.memory_gb = std::atof(proc_field("/proc/meminfo", "MemTotal").c_str()) / 1048576.0;
#if defined(__clang__)
    m.compiler = std::string("clang ") + __VERSION__;
#else
    m.compiler = std::string("gcc ") + __VERSION__;
#endif
    m.flags = ALGVOR_BENCH_FLAGS;
    m.allocator = allocator_description();
    // -dirty only for changes to what is measured: the harness's own outputs (results/,
    // figures/, the report) change while a full run goes on, and would mark its later parts.
    m.revision =
        command_output("git -C '" ALGVOR_SOURCE_DIR "' rev-parse --short HEAD 2>/dev/null");
    if (m.revision.empty())
        m.revision = "unknown";
    else if (!command_output("git -C '" ALGVOR_SOURCE_DIR
                             "' status --porcelain --untracked-files=no"
                             " -- . ':(exclude)papers/emm2013/results'"
                             " ':(exclude)papers/emm2013/figures'"
                             " ':(exclude)papers/emm2013/REPRODUCTION.md' 2>/dev/null")
                  .empty())
        m.revision += "-dirty";
    const std::time_t now = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    m.date = buf;
    return m;
}

nlohmann::json to_json(const Machine& m) {
    return {{"cpu", m.cpu},           {"cores", m.cores}, {"memory_gb", m.memory_gb},
            {"compiler", m.compiler}, {"flags", m.flags}, {"allocator", m.allocator},
            {"revision", m.revision}, {"date", m.date},   {"threads_used", 1}};
}

std::string machine_csv_header() {
    return "revision,date,cpu,cores,compiler,flags,allocator";
}

std::string machine_csv_values(const Machine& m) {
    return csv_field(m.revision) + "," + csv_field(m.date) + "," + csv_field(m.cpu) + "," +
           std::to_string(m.cores) + "," + csv_field(m.compiler) + "," + csv_field(m.flags) + "," +
           csv_field(m.allocator);
}

std::string paper_dir() {
    return ALGVOR_SOURCE_DIR "/papers/emm2013";
}

std::vector<PaperRow> read_paper_table(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error(path + ": cannot read");
    std::string line;
    std::getline(in, line);
    if (line != "diagram,type,n,time_s,boxes")
        throw std::runtime_error(path +
                                 ": line 1: expected the header diagram,type,n,time_s,boxes");
    std::vector<PaperRow> rows;
    int lineno = 1;
    while (std::getline(in, line)) {
        ++lineno;
        if (line.empty())
            continue;
        std::vector<std::string> f;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ','))
            f.push_back(cell);
        if (f.size() != 5)
            throw std::runtime_error(path + ": line " + std::to_string(lineno) +
                                     ": expected 5 fields");
        PaperRow r;
        r.diagram = f[0];
        r.type = f[1];
        try {
            r.n = std::stol(f[2]);
            r.time_s = std::stod(f[3]);
            r.boxes = std::stol(f[4]);
        } catch (const std::exception&) {
            throw std::runtime_error(path + ": line " + std::to_string(lineno) +
                                     ": n, time_s and boxes must be numbers");
        }
        rows.push_back(r);
    }
    return rows;
}

const PaperRow* find_paper_row(const std::vector<PaperRow>& table, const std::string& type,
                               long n) {
    for (const PaperRow& r : table)
        if (r.type == type && r.n == n)
            return &r;
    return nullptr;
}

std::vector<std::string> comma_list(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string x;
    while (std::getline(ss, x, ','))
        if (!x.empty())
            out.push_back(x);
    return out;
}

nlohmann::json read_settings(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error(path + ": cannot read");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
}

std::optional<std::string> cli_refusal(const std::string& scene_text) {
    char dir[] = "/tmp/algvor-probe-XXXXXX";
    if (!mkdtemp(dir))
        throw std::runtime_error("cli_refusal: cannot make a temporary directory");
    const std::string scene = std::string(dir) + "/scene.json";
    {
        std::ofstream f(scene);
        f << scene_text;
    }
    std::string out;
    {
        std::unique_ptr<FILE, int (*)(FILE*)> p(
            popen(("'" ALGVOR_CLI_EXE "' diagram '" + scene + "' -o '" + dir +
                   "/out.geojson' --quiet 2>&1")
                      .c_str(),
                  "r"),
            pclose);
        if (!p)
            throw std::runtime_error("cli_refusal: cannot run " ALGVOR_CLI_EXE);
        char buf[4096];
        while (std::fgets(buf, sizeof buf, p.get()))
            out += buf;
        const int status = pclose(p.release());
        std::remove(scene.c_str());
        std::remove((std::string(dir) + "/out.geojson").c_str());
        ::rmdir(dir);
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
            return std::nullopt;
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r'))
        out.pop_back();
    // The CLI names the temporary file; the scene's place and reason are what matter.
    const std::size_t at = out.find(scene);
    if (at != std::string::npos)
        out.replace(at, scene.size(), "SCENE");
    return out.empty() ? std::string("algvor diagram failed without a message") : out;
}

double Run::median() const {
    return experiments::median(times);
}

DiagramOptions table1_options(double eps, double max_box, bool paper) {
    DiagramOptions o;
    o.eps = eps;
    o.max_box = max_box;
    o.paper = paper;
    o.threads = 1;
    return o;
}

Run run_diagram(const Scene& scene, const DiagramOptions& options, int runs) {
    Run r;
    for (int k = 0; k < runs; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const Diagram d = compute_diagram(scene, options);
        r.times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        r.stats = d.stats;
        r.area = 0;
        r.cells_nonempty = 0;
        for (const Cell& c : d.cells) {
            r.area += c.area;
            r.cells_nonempty += c.polygons.empty() ? 0 : 1;
        }
        r.vertices = long(d.vertices.size());
        r.edges = long(d.edges.size());
    }
    return r;
}

namespace {

// The child's answer: one line of numbers (or "OOM" / "ERR message").
std::string encode(const Run& r) {
    std::ostringstream o;
    o.precision(17);
    const Stats& s = r.stats;
    o << r.times.size();
    for (double t : r.times)
        o << ' ' << t;
    o << ' ' << s.boxes << ' ' << s.leaves << ' ' << s.graph_boxes << ' ' << s.bisector_boxes << ' '
      << s.max_depth << ' ' << s.escalations_ball << ' ' << s.escalations_exact << ' '
      << s.unresolved << ' ' << s.time_subdivision << ' ' << s.time_reconstruction << ' '
      << s.time_total << ' ' << r.cells_nonempty << ' ' << r.area << ' ' << r.vertices << ' '
      << r.edges << '\n';
    return o.str();
}

bool decode(const std::string& line, Run& r) {
    std::istringstream in(line);
    std::size_t k = 0;
    if (!(in >> k))
        return false;
    r.times.resize(k);
    for (double& t : r.times)
        in >> t;
    Stats& s = r.stats;
    in >> s.boxes >> s.leaves >> s.graph_boxes >> s.bisector_boxes >> s.max_depth >>
        s.escalations_ball >> s.escalations_exact >> s.unresolved >> s.time_subdivision >>
        s.time_reconstruction >> s.time_total >> r.cells_nonempty >> r.area >> r.vertices >>
        r.edges;
    return bool(in);
}

void write_all(int fd, const std::string& s) {
    std::size_t done = 0;
    while (done < s.size()) {
        const ssize_t w = ::write(fd, s.data() + done, s.size() - done);
        if (w <= 0)
            return;
        done += std::size_t(w);
    }
}

} // namespace

Outcome run_isolated(const Scene& scene, const DiagramOptions& options, int runs, double limit_s,
                     double memory_gb) {
    Outcome out;
    out.parent_rss_kb = rss_kb();
    int fds[2];
    if (pipe(fds) != 0)
        throw std::runtime_error("run_isolated: pipe failed");
    std::fflush(nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid < 0)
        throw std::runtime_error("run_isolated: fork failed");
    if (pid == 0) {
        ::close(fds[0]);
        const rlim_t bytes = rlim_t(memory_gb * 1073741824.0);
        const rlimit lim{bytes, bytes};
        setrlimit(RLIMIT_AS, &lim);
        int code = 0;
        std::string msg;
        try {
            msg = encode(run_diagram(scene, options, runs));
        } catch (const std::bad_alloc&) {
            msg = "OOM\n", code = 3;
        } catch (const std::exception& e) {
            msg = std::string("ERR ") + e.what() + "\n", code = 4;
        }
        write_all(fds[1], msg);
        ::close(fds[1]);
        _exit(code);
    }
    ::close(fds[1]);
    std::string got;
    bool stopped = false;
    for (;;) {
        const double left =
            limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (left <= 0) {
            kill(pid, SIGKILL);
            stopped = true;
            break;
        }
        pollfd p{fds[0], POLLIN, 0};
        const int ready = poll(&p, 1, int(std::min(left, 1000.0) * 1000) + 1);
        if (ready > 0) {
            char buf[4096];
            const ssize_t n = ::read(fds[0], buf, sizeof buf);
            if (n <= 0)
                break; // the child closed its end: finished or died
            got.append(buf, std::size_t(n));
        }
    }
    ::close(fds[0]);
    int status = 0;
    rusage ru{};
    wait4(pid, &status, 0, &ru);
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.peak_rss_kb = ru.ru_maxrss;
    if (stopped) {
        out.status = format("stopped at the time limit of %.0f s", limit_s);
    } else if (got.rfind("OOM", 0) == 0) {
        out.status = format("out of memory at the limit of %.0f GB (address space)", memory_gb);
    } else if (got.rfind("ERR ", 0) == 0) {
        out.status = "failed: " + got.substr(4, got.find('\n') - 4);
    } else if (WIFSIGNALED(status)) {
        out.status =
            format("died of signal %d (memory limit %.0f GB)", WTERMSIG(status), memory_gb);
    } else if (!decode(got, out.run)) {
        out.status = "failed: no result from the child";
    } else {
        out.ok = true;
        out.status = "ok";
    }
    return out;
}

long rss_kb() {
    return std::atol(proc_field("/proc/self/status", "VmRSS").c_str());
}

long mem_available_kb() {
    return std::atol(proc_field("/proc/meminfo", "MemAvailable").c_str());
}

double median(std::vector<double> v) {
    if (v.empty())
        throw std::invalid_argument("median of an empty list");
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
    const std::size_t n = x.size();
    double mx = 0, my = 0;
    for (std::size_t k = 0; k < n; ++k)
        mx += std::log(x[k]) / double(n), my += std::log(y[k]) / double(n);
    double sxy = 0, sxx = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double dx = std::log(x[k]) - mx;
        sxy += dx * (std::log(y[k]) - my);
        sxx += dx * dx;
    }
    return sxy / sxx;
}

std::string format(const char* fmt, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return buf;
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s) {
        if (c == '"')
            q += '"';
        q += c;
    }
    return q + "\"";
}

double elapsed() {
    static const auto t0 = std::chrono::steady_clock::now();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace algvor::experiments
