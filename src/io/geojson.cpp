#include "src/io/geojson.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string_view>

#ifndef ALGVOR_VERSION
#define ALGVOR_VERSION "unknown"
#endif

namespace algvor {

namespace {

// ---------------------------------------------------------------------------------------------
// Writing: a streaming writer into one string. It is a few times faster than building a
// nlohmann::json tree (no allocation per number), which matters for 10^6 cells.

class Writer {
  public:
    explicit Writer(const GeoJsonSink& sink)
        : sink_(sink), buf_(new char[capacity]), recent_(new Text[recent_size]) {}
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    void raw(std::string_view s) {
        if (s.size() > capacity / 2) {
            flush();
            sink_(s.data(), s.size());
            return;
        }
        char* p = room(s.size());
        std::memcpy(p, s.data(), s.size());
        pos_ += s.size();
    }
    void ch(char c) { *room(1) = c, ++pos_; }

    /// Shortest round-trip form; -0 is written as 0.
    void num(double v, const char* place) {
        char* p = room(32);
        pos_ = std::size_t(put(p, v, place) - buf_.get());
    }
    void integer(long v) {
        char* p = room(24);
        pos_ = std::size_t(std::to_chars(p, p + 24, v).ptr - buf_.get());
    }
    void point(const Point2& q, const char* place) {
        char* p = room(70);
        *p++ = '[';
        p = put(p, q[0], place);
        *p++ = ',';
        p = put(p, q[1], place);
        *p++ = ']';
        pos_ = std::size_t(p - buf_.get());
    }
    void points(const std::vector<Point2>& pts, const char* place) {
        ch('[');
        for (std::size_t i = 0; i < pts.size(); ++i) {
            if (i)
                ch(',');
            point(pts[i], place);
        }
        ch(']');
    }
    void sites(const int* s, std::size_t n) {
        ch('[');
        for (std::size_t i = 0; i < n; ++i) {
            if (i)
                raw(", ");
            integer(s[i]);
        }
        ch(']');
    }
    void flush() {
        if (pos_ > 0)
            sink_(buf_.get(), pos_);
        pos_ = 0;
    }

  private:
    static constexpr std::size_t capacity = std::size_t(1) << 20;

    /// Room for n <= 128 more characters; returns where they go.
    char* room(std::size_t n) {
        if (pos_ + n > capacity)
            flush();
        return buf_.get() + pos_;
    }
    char* put(char* p, double v, const char* place) {
        if (!std::isfinite(v))
            throw std::invalid_argument(std::string("to_geojson: ") + place +
                                        " is not a finite number");
        if (v == 0)
            v = 0; // -0 -> 0
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        Text& t = recent_[(bits * 0x9E3779B97F4A7C15u) >> (64 - recent_bits)];
        if (t.bits != bits) {
            t.bits = bits;
            t.len = static_cast<unsigned char>(std::to_chars(t.text, t.text + 24, v).ptr - t.text);
        }
        std::memcpy(p, t.text, sizeof t.text);
        return p + t.len;
    }

    const GeoJsonSink& sink_;
    std::unique_ptr<char[]> buf_;
    std::size_t pos_ = 0;
    // The text of recently written numbers, direct-mapped by the bits of the double. A vertex
    // of a cell's boundary is written two or three times (by each cell around it and by the
    // edge), and std::to_chars took about 570 instructions a number (8% of random point
    // n = 800): 78% of the numbers of that diagram, 64% at n = 10^4, are found here.
    struct Text {
        std::uint64_t bits = 0x7ff8000000000000u; // a NaN: no finite number written yet
        unsigned char len = 0;
        char text[24]; // the longest shortest form: -1.2345678901234567e-308
    };
    static constexpr int recent_bits = 17;
    static constexpr std::size_t recent_size = std::size_t(1) << recent_bits;
    std::unique_ptr<Text[]> recent_;
};

std::size_t estimate_size(const Diagram& d) {
    std::size_t pts = 0;
    for (const Cell& c : d.cells)
        for (const Polygon& p : c.polygons) {
            pts += p.outer.pts.size();
            for (const Ring& h : p.holes)
                pts += h.pts.size();
        }
    for (const Edge& e : d.edges)
        pts += e.pts.size();
    return 1024 + 40 * pts + 140 * (d.cells.size() + d.edges.size() + d.vertices.size());
}

} // namespace

std::string to_geojson(const Diagram& d) {
    std::string out;
    out.reserve(estimate_size(d));
    write_geojson(d, [&](const char* p, std::size_t n) { out.append(p, n); });
    return out;
}

void write_geojson(const Diagram& d, const GeoJsonSink& sink) {
    Writer w(sink);
    w.raw("{\"type\": \"FeatureCollection\", \"features\": [");
    bool first = true;
    auto begin_feature = [&](const char* geometry) {
        w.raw(first ? "\n" : ",\n");
        first = false;
        w.raw("{\"type\": \"Feature\", \"geometry\": {\"type\": \"");
        w.raw(geometry);
        w.raw("\", \"coordinates\": ");
    };

    for (const Cell& c : d.cells) {
        begin_feature("MultiPolygon");
        w.ch('[');
        for (std::size_t k = 0; k < c.polygons.size(); ++k) {
            const Polygon& p = c.polygons[k];
            if (k)
                w.ch(',');
            w.ch('[');
            w.points(p.outer.pts, "a cell's coordinate");
            for (const Ring& h : p.holes) {
                w.ch(',');
                w.points(h.pts, "a cell's coordinate");
            }
            w.ch(']');
        }
        w.raw("]}, \"properties\": {\"kind\": \"cell\", \"site\": ");
        w.integer(c.site);
        w.raw(", \"area\": ");
        w.num(c.area, "a cell's area");
        w.raw("}}");
    }
    for (const Edge& e : d.edges) {
        begin_feature("LineString");
        w.points(e.pts, "an edge's coordinate");
        w.raw("}, \"properties\": {\"kind\": \"edge\", \"sites\": ");
        w.sites(e.sites.data(), e.sites.size());
        w.raw("}}");
    }
    for (const Vertex& v : d.vertices) {
        begin_feature("Point");
        w.point(v.p, "a vertex's coordinate");
        w.raw("}, \"properties\": {\"kind\": \"vertex\", \"sites\": ");
        w.sites(v.sites.data(), v.sites.size());
        w.raw(", \"certificate\": \"");
        w.raw(to_string(v.certificate));
        w.raw("\"}}");
    }

    const Stats& s = d.stats;
    w.raw("\n],\n\"algvor\": {\"version\": \"" ALGVOR_VERSION "\", \"domain\": [");
    for (int i = 0; i < 4; ++i) {
        if (i)
            w.raw(", ");
        w.num(d.domain[std::size_t(i)], "domain");
    }
    w.raw("], \"eps\": ");
    w.num(d.eps, "eps");
    w.raw(", \"max_box\": ");
    w.num(d.max_box, "max_box");
    w.raw(", \"stats\": {\"boxes\": ");
    w.integer(s.boxes);
    w.raw(", \"leaves\": ");
    w.integer(s.leaves);
    w.raw(", \"graph_boxes\": ");
    w.integer(s.graph_boxes);
    w.raw(", \"bisector_boxes\": "); // an extension of FORMATS.md's stats
    w.integer(s.bisector_boxes);
    w.raw(", \"max_depth\": ");
    w.integer(s.max_depth);
    w.raw(", \"escalations\": {\"ball\": ");
    w.integer(s.escalations_ball);
    w.raw(", \"exact\": ");
    w.integer(s.escalations_exact);
    w.raw("}, \"unresolved\": ");
    w.integer(s.unresolved);
    if (s.ladder_envelopes > 0) { // an extension of FORMATS.md's stats, only when it happens
        w.raw(", \"ladder_envelopes\": ");
        w.integer(s.ladder_envelopes);
    }
    if (s.unmeshed_leaves > 0) { // an extension of FORMATS.md's stats, only when it happens
        w.raw(", \"unmeshed_leaves\": ");
        w.integer(s.unmeshed_leaves);
        w.raw(", \"unmeshed_area\": ");
        w.num(s.unmeshed_area, "stats.unmeshed_area");
    }
    // The timings stay last: they are the only bytes that differ between two runs.
    w.raw(", \"time_s\": {\"subdivision\": ");
    w.num(s.time_subdivision, "stats.time_s.subdivision");
    w.raw(", \"reconstruction\": ");
    w.num(s.time_reconstruction, "stats.time_s.reconstruction");
    w.raw(", \"total\": ");
    w.num(s.time_total, "stats.time_s.total");
    w.raw("}}}}\n");
    w.flush();
}

// ---------------------------------------------------------------------------------------------
// Reading: a parser directed by the shape of our GeoJSON. A general JSON tree of a 10^5-cell
// diagram costs one allocation per position and several times the text's size in memory;
// here the coordinates go straight into flat arrays, and only the small members (properties,
// the "algvor" member) become a little tree. Any valid JSON is read (unknown members are
// skipped); any invalid JSON is refused with its line and column.

namespace {

[[noreturn]] void bad(const std::string& place, const std::string& what) {
    throw GeoJsonError(place + ": " + what);
}

std::string at(const std::string& place, std::size_t i) {
    return place + "[" + std::to_string(i) + "]";
}

/// A small JSON value (properties, the algvor member).
struct Value {
    enum class Kind : unsigned char { null, boolean, number, string, array, object };
    Kind kind = Kind::null;
    bool integral = false; ///< a number written without fraction or exponent
    bool boolean = false;
    double num = 0;
    long long inum = 0; ///< the number, when integral and within range
    std::string str;
    std::vector<Value> items;
    std::vector<std::pair<std::string, Value>> members;

    const Value* find(const char* key) const {
        for (auto it = members.rbegin(); it != members.rend(); ++it) // the last one wins
            if (it->first == key)
                return &it->second;
        return nullptr;
    }
};

const Value& member(const Value& obj, const char* key, const std::string& place) {
    if (obj.kind != Value::Kind::object)
        bad(place, "is not an object");
    const Value* v = obj.find(key);
    if (!v)
        bad(place, std::string("has no member \"") + key + "\"");
    return *v;
}

double number_of(const Value& v, const std::string& place) {
    if (v.kind != Value::Kind::number)
        bad(place, "is not a number");
    return v.num;
}

long integer(const Value& v, const std::string& place) {
    if (v.kind == Value::Kind::number) {
        if (v.integral && v.inum == (long long)(long(v.inum)))
            return long(v.inum);
        if (!v.integral && v.num == std::floor(v.num) && std::fabs(v.num) < 9e15)
            return long(v.num);
    }
    bad(place, "is not an integer");
}

const std::string& string_of(const Value& v, const std::string& place) {
    if (v.kind != Value::Kind::string)
        bad(place, "is not a string");
    return v.str;
}

std::vector<int> site_list(const Value& v, const std::string& place) {
    if (v.kind != Value::Kind::array)
        bad(place, "is not an array");
    std::vector<int> s;
    for (std::size_t i = 0; i < v.items.size(); ++i) {
        const long k = integer(v.items[i], at(place, i));
        if (k < 0 || k > 2147483647L)
            bad(at(place, i), "is not a site index");
        s.push_back(int(k));
    }
    return s;
}

Certificate certificate_of(const Value& v, const std::string& place) {
    const std::string& s = string_of(v, place);
    for (Certificate c :
         {Certificate::interval, Certificate::ball, Certificate::exact, Certificate::unresolved})
        if (s == to_string(c))
            return c;
    bad(place, "is not one of interval, ball, exact, unresolved");
}

/// Nested arrays of numbers (a geometry's coordinates) as a flat list of events.
struct Coords {
    enum : unsigned char { open, close, number };
    std::vector<unsigned char> ev;
    std::vector<double> nums;
    void clear() {
        ev.clear();
        nums.clear();
    }
};

/// Reads Coords back by the shape a geometry type asks for.
class CoordReader {
  public:
    explicit CoordReader(const Coords& c) : c_(c) {}

    Point2 position(const std::string& place) {
        if (!take(Coords::open))
            bad(place, "is not a position [x, y]");
        Point2 p{0, 0};
        int n = 0;
        while (peek() == Coords::number) {
            const double v = c_.nums[num_++];
            ++ev_;
            if (n < 2)
                p[std::size_t(n)] = v;
            ++n;
        }
        if (n < 2 || !take(Coords::close))
            bad(place, "is not a position [x, y]");
        return p;
    }
    std::vector<Point2> positions(const std::string& place) {
        if (!take(Coords::open))
            bad(place, "is not an array of positions");
        std::vector<Point2> pts;
        for (std::size_t i = 0; !take(Coords::close); ++i)
            pts.push_back(position(at(place, i)));
        return pts;
    }
    Ring ring(const std::string& place) {
        Ring r{positions(place)};
        if (r.pts.size() < 4)
            bad(place, "is a ring of fewer than 4 positions");
        if (r.pts.front() != r.pts.back())
            bad(place, "is not closed (first position != last)");
        return r;
    }
    std::vector<Polygon> multipolygon(const std::string& place) {
        if (!take(Coords::open))
            bad(place, "is not an array of polygons");
        std::vector<Polygon> polys;
        for (std::size_t k = 0; !take(Coords::close); ++k) {
            const std::string pk = at(place, k);
            if (!take(Coords::open))
                bad(pk, "is not an array of rings");
            if (take(Coords::close))
                bad(pk, "is a polygon without rings");
            Polygon p;
            p.outer = ring(at(pk, 0));
            for (std::size_t r = 1; !take(Coords::close); ++r)
                p.holes.push_back(ring(at(pk, r)));
            polys.push_back(std::move(p));
        }
        return polys;
    }
    bool at_end() const { return ev_ == c_.ev.size(); }

  private:
    int peek() const { return ev_ < c_.ev.size() ? c_.ev[ev_] : -1; }
    bool take(unsigned char e) {
        if (peek() != e)
            return false;
        ++ev_;
        return true;
    }
    const Coords& c_;
    std::size_t ev_ = 0, num_ = 0;
};

class Parser {
  public:
    explicit Parser(const std::string& text)
        : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()) {}

    Diagram document() {
        ws();
        if (p_ == end_)
            syntax("empty text (no JSON value)");
        if (*p_ != '{') {
            skip_value(0);
            bad("the document", "is not a JSON object");
        }
        Diagram d;
        bool have_type = false, have_features = false, have_algvor = false;
        object([&](const std::string& key) {
            if (key == "type") {
                Value v = small(0);
                if (string_of(v, "type") != "FeatureCollection")
                    bad("type", "is not \"FeatureCollection\"");
                have_type = true;
            } else if (key == "features") {
                features(d);
                have_features = true;
            } else if (key == "algvor") {
                algvor_member(small(0), d);
                have_algvor = true;
            } else {
                skip_value(0);
            }
        });
        ws();
        if (p_ != end_)
            syntax("text after the JSON value");
        if (!have_type)
            bad("the document", "has no member \"type\"");
        if (!have_features)
            bad("the document", "has no member \"features\"");
        if (!have_algvor)
            bad("the document", "has no member \"algvor\"");
        return d;
    }

  private:
    static constexpr int max_depth = 256;

    [[noreturn]] void syntax(const std::string& what) const {
        long line = 1, col = 1;
        for (const char* q = begin_; q < p_; ++q) {
            if (*q == '\n') {
                ++line;
                col = 1;
            } else {
                ++col;
            }
        }
        throw GeoJsonError("line " + std::to_string(line) + ", column " + std::to_string(col) +
                           ": not JSON: " + what);
    }

    void ws() {
        while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t'))
            ++p_;
    }
    void expect(char c) {
        ws();
        if (p_ == end_)
            syntax(std::string("the text ends where '") + c + "' is due");
        if (*p_ != c)
            syntax(std::string("'") + c + "' expected");
        ++p_;
    }

    /// Calls f(key) for each member of an object, with p_ at the member's value; f must
    /// consume the value.
    template <class F> void object(F&& f) {
        expect('{');
        ws();
        if (p_ < end_ && *p_ == '}') {
            ++p_;
            return;
        }
        std::string key;
        for (;;) {
            ws();
            if (p_ == end_ || *p_ != '"')
                syntax("a member name (a string) expected");
            string(key);
            expect(':');
            ws();
            f(key);
            ws();
            if (p_ == end_)
                syntax("the text ends inside an object");
            if (*p_ == ',') {
                ++p_;
                continue;
            }
            if (*p_ == '}') {
                ++p_;
                return;
            }
            syntax("',' or '}' expected");
        }
    }

    /// Calls f(index) for each element of an array, with p_ at the element.
    template <class F> void array(F&& f) {
        expect('[');
        ws();
        if (p_ < end_ && *p_ == ']') {
            ++p_;
            return;
        }
        for (std::size_t i = 0;; ++i) {
            ws();
            f(i);
            ws();
            if (p_ == end_)
                syntax("the text ends inside an array");
            if (*p_ == ',') {
                ++p_;
                continue;
            }
            if (*p_ == ']') {
                ++p_;
                return;
            }
            syntax("',' or ']' expected");
        }
    }

    void string(std::string& out) {
        out.clear();
        ++p_; // the opening quote
        for (;;) {
            const char* q = p_;
            while (q < end_ && *q != '"' && *q != '\\' && (unsigned char)(*q) >= 0x20)
                ++q;
            out.append(p_, q);
            p_ = q;
            if (p_ == end_)
                syntax("the text ends inside a string");
            if (*p_ == '"') {
                ++p_;
                return;
            }
            if ((unsigned char)(*p_) < 0x20)
                syntax("a control character inside a string");
            ++p_; // backslash
            if (p_ == end_)
                syntax("the text ends inside a string");
            const char c = *p_++;
            switch (c) {
            case '"':
                out += '"';
                break;
            case '\\':
                out += '\\';
                break;
            case '/':
                out += '/';
                break;
            case 'b':
                out += '\b';
                break;
            case 'f':
                out += '\f';
                break;
            case 'n':
                out += '\n';
                break;
            case 'r':
                out += '\r';
                break;
            case 't':
                out += '\t';
                break;
            case 'u': {
                unsigned cp = hex4();
                if (cp >= 0xD800 && cp < 0xDC00) {
                    if (end_ - p_ < 6 || p_[0] != '\\' || p_[1] != 'u')
                        syntax("an unpaired surrogate in \\u escapes");
                    p_ += 2;
                    const unsigned lo = hex4();
                    if (lo < 0xDC00 || lo >= 0xE000)
                        syntax("an unpaired surrogate in \\u escapes");
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                } else if (cp >= 0xDC00 && cp < 0xE000) {
                    syntax("an unpaired surrogate in \\u escapes");
                }
                utf8(out, cp);
                break;
            }
            default:
                --p_, syntax("an invalid escape in a string");
            }
        }
    }
    unsigned hex4() {
        if (end_ - p_ < 4)
            syntax("a \\u escape needs four hexadecimal digits");
        unsigned v = 0;
        for (int i = 0; i < 4; ++i, ++p_) {
            const char c = *p_;
            v <<= 4;
            if (c >= '0' && c <= '9')
                v |= unsigned(c - '0');
            else if (c >= 'a' && c <= 'f')
                v |= unsigned(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F')
                v |= unsigned(c - 'A' + 10);
            else
                syntax("a \\u escape needs four hexadecimal digits");
        }
        return v;
    }
    static void utf8(std::string& out, unsigned cp) {
        if (cp < 0x80) {
            out += char(cp);
        } else if (cp < 0x800) {
            out += char(0xC0 | (cp >> 6));
            out += char(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += char(0xE0 | (cp >> 12));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        } else {
            out += char(0xF0 | (cp >> 18));
            out += char(0x80 | ((cp >> 12) & 0x3F));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        }
    }

    /// A JSON number (its grammar checked here), as the double it rounds to.
    double number(bool* integral = nullptr, long long* inum = nullptr) {
        const char* s = p_;
        const char* q = p_;
        if (q < end_ && *q == '-')
            ++q;
        if (q == end_ || !(*q >= '0' && *q <= '9'))
            syntax("a value expected");
        if (*q == '0')
            ++q;
        else
            while (q < end_ && *q >= '0' && *q <= '9')
                ++q;
        bool integer = true;
        if (q < end_ && *q == '.') {
            integer = false;
            ++q;
            if (q == end_ || !(*q >= '0' && *q <= '9'))
                p_ = q, syntax("a digit expected");
            while (q < end_ && *q >= '0' && *q <= '9')
                ++q;
        }
        if (q < end_ && (*q == 'e' || *q == 'E')) {
            integer = false;
            ++q;
            if (q < end_ && (*q == '+' || *q == '-'))
                ++q;
            if (q == end_ || !(*q >= '0' && *q <= '9'))
                p_ = q, syntax("a digit expected");
            while (q < end_ && *q >= '0' && *q <= '9')
                ++q;
        }
        double v = 0;
        const auto r = std::from_chars(s, q, v);
        if (r.ec == std::errc::result_out_of_range) {
            // from_chars leaves v alone then: strtod tells overflow (refused) from underflow
            // (the nearest double, zero or subnormal, as any JSON reader takes it)
            v = std::strtod(std::string(s, q).c_str(), nullptr);
            if (std::isinf(v))
                syntax("a number beyond the range of doubles");
        } else if (r.ec != std::errc() || r.ptr != q) {
            syntax("a malformed number");
        }
        if (integral) {
            *integral = integer;
            long long k = 0;
            const auto ri = std::from_chars(s, q, k);
            if (integer && ri.ec == std::errc() && ri.ptr == q)
                *inum = k;
            else
                *integral = false;
        }
        p_ = q;
        return v;
    }

    void literal(const char* word) {
        const std::size_t n = std::strlen(word);
        if (std::size_t(end_ - p_) < n || std::memcmp(p_, word, n) != 0)
            syntax("a value expected");
        p_ += n;
    }

    void skip_value(int depth) {
        if (depth > max_depth)
            syntax("nested too deeply");
        ws();
        if (p_ == end_)
            syntax("the text ends where a value is due");
        switch (*p_) {
        case '{':
            object([&](const std::string&) { skip_value(depth + 1); });
            return;
        case '[':
            array([&](std::size_t) { skip_value(depth + 1); });
            return;
        case '"':
            string(scratch_);
            return;
        case 't':
            literal("true");
            return;
        case 'f':
            literal("false");
            return;
        case 'n':
            literal("null");
            return;
        default:
            (void)number();
            return;
        }
    }

    Value small(int depth) {
        if (depth > max_depth)
            syntax("nested too deeply");
        ws();
        if (p_ == end_)
            syntax("the text ends where a value is due");
        Value v;
        switch (*p_) {
        case '{':
            v.kind = Value::Kind::object;
            object([&](const std::string& key) { v.members.emplace_back(key, small(depth + 1)); });
            break;
        case '[':
            v.kind = Value::Kind::array;
            array([&](std::size_t) { v.items.push_back(small(depth + 1)); });
            break;
        case '"':
            v.kind = Value::Kind::string;
            string(v.str);
            break;
        case 't':
            literal("true");
            v.kind = Value::Kind::boolean;
            v.boolean = true;
            break;
        case 'f':
            literal("false");
            v.kind = Value::Kind::boolean;
            break;
        case 'n':
            literal("null");
            break;
        default:
            v.kind = Value::Kind::number;
            v.num = number(&v.integral, &v.inum);
        }
        return v;
    }

    /// Nested arrays of numbers into `c`; `bad_place` names them if anything else is there.
    void coords(Coords& c, const std::string& bad_place, int depth) {
        if (depth > max_depth)
            syntax("nested too deeply");
        ws();
        if (p_ == end_)
            syntax("the text ends where a value is due");
        if (*p_ == '[') {
            c.ev.push_back(Coords::open);
            array([&](std::size_t) { coords(c, bad_place, depth + 1); });
            c.ev.push_back(Coords::close);
        } else if (*p_ == '-' || (*p_ >= '0' && *p_ <= '9')) {
            c.ev.push_back(Coords::number);
            c.nums.push_back(number());
        } else {
            skip_value(depth);
            bad(bad_place, "holds something that is neither an array nor a number");
        }
    }

    void features(Diagram& d) {
        ws();
        if (p_ == end_ || *p_ != '[') {
            skip_value(0);
            bad("features", "is not an array");
        }
        array([&](std::size_t i) { feature(d, at("features", i)); });
    }

    void feature(Diagram& d, const std::string& fp) {
        ws();
        if (p_ == end_ || *p_ != '{') {
            skip_value(0);
            bad(fp, "is not an object");
        }
        const std::string gp = fp + ".geometry", pp = fp + ".properties", cp = gp + ".coordinates";
        bool have_type = false, have_geometry = false, have_props = false, have_coords = false;
        std::string gtype;
        Value props;
        coords_.clear();
        object([&](const std::string& key) {
            if (key == "type") {
                if (string_of(small(0), fp + ".type") != "Feature")
                    bad(fp + ".type", "is not \"Feature\"");
                have_type = true;
            } else if (key == "geometry") {
                if (p_ == end_ || *p_ != '{') {
                    skip_value(0);
                    bad(gp, "is not an object");
                }
                have_geometry = true;
                object([&](const std::string& gkey) {
                    if (gkey == "type") {
                        gtype = string_of(small(0), gp + ".type");
                    } else if (gkey == "coordinates") {
                        coords_.clear();
                        coords(coords_, cp, 0);
                        have_coords = true;
                    } else {
                        skip_value(0);
                    }
                });
            } else if (key == "properties") {
                props = small(0);
                have_props = true;
            } else {
                skip_value(0);
            }
        });
        if (!have_type)
            bad(fp, "has no member \"type\"");
        if (!have_geometry)
            bad(fp, "has no member \"geometry\"");
        if (!have_props)
            bad(fp, "has no member \"properties\"");
        if (gtype.empty())
            bad(gp, "has no member \"type\"");
        if (!have_coords)
            bad(gp, "has no member \"coordinates\"");

        CoordReader cr(coords_);
        const std::string& kind = string_of(member(props, "kind", pp), pp + ".kind");
        if (kind == "cell") {
            if (gtype != "MultiPolygon")
                bad(gp + ".type", "is not \"MultiPolygon\" for a cell");
            Cell c;
            const long site = integer(member(props, "site", pp), pp + ".site");
            if (site < 0 || site > 2147483647L)
                bad(pp + ".site", "is not a site index");
            c.site = int(site);
            c.area = number_of(member(props, "area", pp), pp + ".area");
            c.polygons = cr.multipolygon(cp);
            d.cells.push_back(std::move(c));
        } else if (kind == "edge") {
            if (gtype != "LineString")
                bad(gp + ".type", "is not \"LineString\" for an edge");
            Edge e;
            e.pts = cr.positions(cp);
            if (e.pts.size() < 2)
                bad(cp, "has fewer than 2 positions");
            const std::vector<int> s = site_list(member(props, "sites", pp), pp + ".sites");
            if (s.size() != 2)
                bad(pp + ".sites", "does not hold 2 sites");
            e.sites = {s[0], s[1]};
            d.edges.push_back(std::move(e));
        } else if (kind == "vertex") {
            if (gtype != "Point")
                bad(gp + ".type", "is not \"Point\" for a vertex");
            Vertex v;
            v.p = cr.position(cp);
            v.sites = site_list(member(props, "sites", pp), pp + ".sites");
            v.certificate = certificate_of(member(props, "certificate", pp), pp + ".certificate");
            d.vertices.push_back(std::move(v));
        } else {
            bad(pp + ".kind", "is not one of cell, edge, vertex");
        }
        if (!cr.at_end())
            bad(cp, "does not have the shape of a " + gtype);
    }

    static void algvor_member(const Value& a, Diagram& d) {
        const Value& dom = member(a, "domain", "algvor");
        if (dom.kind != Value::Kind::array || dom.items.size() != 4)
            bad("algvor.domain", "is not an array of 4 numbers");
        for (std::size_t i = 0; i < 4; ++i)
            d.domain[i] = number_of(dom.items[i], at("algvor.domain", i));
        d.eps = number_of(member(a, "eps", "algvor"), "algvor.eps");
        d.max_box = number_of(member(a, "max_box", "algvor"), "algvor.max_box");
        const Value& st = member(a, "stats", "algvor");
        const std::string sp = "algvor.stats";
        Stats& s = d.stats;
        s.boxes = integer(member(st, "boxes", sp), sp + ".boxes");
        s.leaves = integer(member(st, "leaves", sp), sp + ".leaves");
        s.graph_boxes = integer(member(st, "graph_boxes", sp), sp + ".graph_boxes");
        if (const Value* b = st.find("bisector_boxes")) // optional: not in FORMATS.md's list
            s.bisector_boxes = integer(*b, sp + ".bisector_boxes");
        s.max_depth = int(integer(member(st, "max_depth", sp), sp + ".max_depth"));
        const std::string ep = sp + ".escalations";
        const Value& esc = member(st, "escalations", sp);
        s.escalations_ball = integer(member(esc, "ball", ep), ep + ".ball");
        s.escalations_exact = integer(member(esc, "exact", ep), ep + ".exact");
        s.unresolved = integer(member(st, "unresolved", sp), sp + ".unresolved");
        if (const Value* e = st.find("ladder_envelopes")) // optional, as written
            s.ladder_envelopes = integer(*e, sp + ".ladder_envelopes");
        if (const Value* u = st.find("unmeshed_leaves")) // optional, as written
            s.unmeshed_leaves = integer(*u, sp + ".unmeshed_leaves");
        if (const Value* u = st.find("unmeshed_area"))
            s.unmeshed_area = number_of(*u, sp + ".unmeshed_area");
        const std::string tp = sp + ".time_s";
        const Value& t = member(st, "time_s", sp);
        s.time_subdivision = number_of(member(t, "subdivision", tp), tp + ".subdivision");
        s.time_reconstruction = number_of(member(t, "reconstruction", tp), tp + ".reconstruction");
        s.time_total = number_of(member(t, "total", tp), tp + ".total");
    }

    const char* begin_;
    const char* p_;
    const char* end_;
    std::string scratch_;
    Coords coords_;
};

} // namespace

Diagram from_geojson(const std::string& text) {
    return Parser(text).document();
}

} // namespace algvor
