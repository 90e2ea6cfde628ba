// What the reproduction programs (table1, figures, bench_diagram) share: the machine record,
// the paper's data and settings (papers/emm2013/), timed diagram runs, CSV/JSON helpers.
//
// Contract
// - `machine()` describes where and how the numbers were made: CPU model, core count, total
//   memory, compiler and flags of this build, git revision of the source tree (with -dirty
//   when it has uncommitted changes outside the harness's own outputs in papers/emm2013:
//   results/, figures/, REPRODUCTION.md), UTC date. Every CSV row and every JSON output carries it.
// - `read_paper_table` and `read_settings` read papers/emm2013/table1.csv and settings.json;
//   a file that cannot be read or does not have the documented shape throws std::runtime_error
//   naming the file and the place.
// - `run_diagram` runs compute_diagram `runs` times on one scene and keeps every wall-clock
//   time (the median is what the tables report); the statistics are those of the last run
//   (they are identical in every run: compute_diagram is deterministic).
// - Nothing here reads the clock except to time runs and date the machine record.
#pragma once

#include "src/diagram/compute.hpp"
#include "src/scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace algvor::experiments {

struct Machine {
    std::string cpu, compiler, flags, revision, date;
    std::string allocator; ///< what this process's malloc is (jemalloc: version, huge pages)
    unsigned cores = 0;
    double memory_gb = 0;
};

Machine machine();
nlohmann::json to_json(const Machine& m);
/// The machine as CSV columns (header and values, in the same order).
std::string machine_csv_header();
std::string machine_csv_values(const Machine& m);

/// papers/emm2013 (the source tree's copy), or the directory given.
std::string paper_dir();

struct PaperRow {
    std::string diagram; ///< the paper's name of the row ("Euclidean", "l4 metric", ...)
    std::string type;    ///< our random scene type (point, anisotropic, lp4, lp8)
    long n = 0;
    double time_s = 0;
    long boxes = 0;
};
std::vector<PaperRow> read_paper_table(const std::string& path);
/// The row for (type, n), or nullptr.
const PaperRow* find_paper_row(const std::vector<PaperRow>& table, const std::string& type, long n);

/// Whether the `algvor` command line (the build's own binary) computes diagrams of this scene:
/// it runs `algvor diagram` on the scene text (written to a temporary file) and returns the
/// error line it printed when it refused (exit status 2), or nothing when it accepted. The
/// harness draws and times only what the command line accepts: the library may evaluate
/// fields (the implicit ones, say) that its meshing cannot prove yet, and the CLI is where that
/// is decided.
std::optional<std::string> cli_refusal(const std::string& scene_text);

/// The non-empty items of a comma-separated list ("a,b,,c": a, b, c), for the options.
std::vector<std::string> comma_list(const std::string& s);

/// settings.json, parsed (its shape is checked where it is read).
nlohmann::json read_settings(const std::string& path);

struct Run {
    std::vector<double> times; ///< wall-clock seconds of every run, in order
    Stats stats;               ///< of the last run
    long cells_nonempty = 0;
    double area = 0; ///< sum of the cell areas (the domain's area when the cells tile it)
    long vertices = 0, edges = 0;
    double median() const;
};

DiagramOptions table1_options(double eps, double max_box, bool paper);
Run run_diagram(const Scene& scene, const DiagramOptions& options, int runs);

/// A run in a child process (fork), under a wall-clock limit and an address-space limit
/// (RLIMIT_AS), so that a run that would take too long or too much memory is measured as
/// such (and stopped) instead of stalling or sinking the machine.
struct Outcome {
    bool ok = false;
    std::string status;      ///< "ok", or what stopped it, with the limit
    Run run;                 ///< when ok
    long peak_rss_kb = -1;   ///< the child's peak resident set (getrusage ru_maxrss)
    long parent_rss_kb = -1; ///< this process's resident set at the fork (the child starts so)
    double wall_s = 0;       ///< until the child ended or was stopped
};
Outcome run_isolated(const Scene& scene, const DiagramOptions& options, int runs, double limit_s,
                     double memory_gb);

/// Median of a non-empty list.
double median(std::vector<double> v);
/// Least-squares slope of log(y) against log(x) (at least two points, all positive).
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y);

/// printf into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
/// A CSV field: quoted when it holds a comma, quote or newline.
std::string csv_field(const std::string& s);
/// Standard output of a shell command, trailing newlines removed ("" if it cannot start).
std::string command_output(const std::string& cmd);
/// The resident set of this process (VmRSS), and MemAvailable of the machine, in KB.
long rss_kb();
long mem_available_kb();
/// Elapsed seconds since the first call (the progress lines' clock).
double elapsed();

} // namespace algvor::experiments
