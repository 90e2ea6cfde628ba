// Reconstruction of the cells and of the Voronoi graph from the meshed leaves.
//
// Contract
// - `assemble_cells`: the cell of site i is the union of the leaf polygons labelled i.
//   Edges shared by two such polygons appear twice, in opposite directions, with identical
//   end points (segments.hpp guarantees the shared points), and cancel; what is left closes
//   into rings. Counter-clockwise rings are outer boundaries, clockwise ones holes, each
//   given to the smallest outer ring that contains it. Cells may be empty, disconnected, or
//   have holes.
// - `assemble_edges`: leaf arcs of one pair chain across leaves at shared transition points
//   into maximal polylines, which end at vertices or on the domain's boundary.
// - Both read the leaves' output as `MeshedLeaves`: what mesh_leaf gave each leaf, moved
//   into compact storage as soon as the leaf is done (its LeafOutput is scratch, reused), in
//   leaf order. One heap block per polygon and per arc, each with push_back's spare room,
//   and a LeafOutput per leaf were the largest part of the peak memory (random anisotropic
//   n = 10^4: about 120 of 410 MB at the end of the meshing).
#pragma once

#include "src/diagram/diagram.hpp"
#include "src/mesh/faces.hpp"

#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

namespace algvor {

/// Point sequences stored back to back in blocks of a fixed size (a run longer than a block
/// gets one of its own): no block moves as more are added, so nothing is held twice while
/// the store grows.
class PointRuns {
  public:
    struct Run {
        std::uint32_t block = 0, offset = 0, count = 0;
    };
    Run add(const std::vector<Point2>& pts) { return add(pts.data(), pts.size(), nullptr, 0); }
    /// The run of a's n points followed by b's m (a chain that wraps around a polygon's end).
    Run add(const Point2* a, std::size_t n, const Point2* b, std::size_t m) {
        const std::size_t total = n + m;
        if (blocks_.empty() || blocks_.back().cap - blocks_.back().size < total)
            new_block(total);
        Block& k = blocks_.back();
        const Run r{std::uint32_t(blocks_.size() - 1), k.size, std::uint32_t(total)};
        Point2* to = k.p.get() + k.size;
        copy(to, a, n);
        copy(to + n, b, m);
        k.size += std::uint32_t(total);
        return r;
    }
    const Point2* data(Run r) const { return blocks_[r.block].p.get() + r.offset; }
    void clear() { blocks_.clear(); }

  private:
    // Runs of up to 4 points (most are) copied in place, longer ones by memcpy (its call for
    // each run of 1 or 2 points: 0.5M instructions, random point n = 800).
    static void copy(Point2* to, const Point2* from, std::size_t n) {
        switch (n) {
        case 4:
            to[3] = from[3];
            [[fallthrough]];
        case 3:
            to[2] = from[2];
            [[fallthrough]];
        case 2:
            to[1] = from[1];
            [[fallthrough]];
        case 1:
            to[0] = from[0];
            [[fallthrough]];
        case 0:
            return;
        default:
            std::memcpy(static_cast<void*>(to), from, n * sizeof(Point2));
        }
    }
    // Blocks of 4 KiB. (1 KiB ones were chosen to reuse the holes that the leaves' bisector
    // data leave in the heap as they are freed during the meshing, measured on glibc's malloc:
    // random anisotropic n = 10^4, peak RSS 1 MiB blocks 321 MB, 4 KiB 319, 2 KiB 320, 1 KiB
    // 306, 512 B 311, 256 B 304. On jemalloc, algvor's allocator (src/cli/allocator.cpp), each
    // 1 KiB block cost about 740 instructions in operator new. Random point n = 800,
    // compute_diagram, and peak RSS (three runs each) of random anisotropic n = 10^4: 1 KiB
    // 120.85M, 163.0-165.2 MB; 4 KiB 120.52M, 163.1-163.2 MB; 8 KiB 120.08M, 167.5-170.5 MB;
    // 16 KiB 119.80M, 167.0 MB. Random point n = 10^5: 548-550 MB with 1 KiB, 535-540 with
    // 4 KiB or 8 KiB.)
    static constexpr std::size_t block_points = std::size_t(1) << 8;
    // (Raw blocks, filled by memcpy: std::vector::insert of each run cost about 60
    // instructions a call more, random point n = 800.)
    struct Block {
        std::unique_ptr<Point2[]> p;
        std::uint32_t size = 0, cap = 0;
    };
    void new_block(std::size_t n);
    std::vector<Block> blocks_;
};

/// Records appended in chunks of a fixed count that never move (as a deque, whose
/// out-of-line push_back cost 45 instructions a polygon, random point n = 800), read in order.
template <class T> class Chunks {
  public:
    Chunks() = default;
    // A moved-from Chunks is empty (its write position must not point into the chunks it
    // gave away).
    Chunks(Chunks&& o) noexcept
        : chunks_(std::move(o.chunks_)), next_(o.next_), left_(o.left_), size_(o.size_) {
        o.reset();
    }
    Chunks& operator=(Chunks&& o) noexcept {
        if (this != &o) {
            chunks_ = std::move(o.chunks_);
            next_ = o.next_;
            left_ = o.left_;
            size_ = o.size_;
            o.reset();
        }
        return *this;
    }
    Chunks(const Chunks&) = delete;
    Chunks& operator=(const Chunks&) = delete;

    void push_back(const T& v) {
        if (left_ == 0)
            new_chunk();
        *next_++ = v;
        --left_;
        ++size_;
    }
    std::size_t size() const { return size_; }
    /// f(record) for each record in order.
    template <class F> void for_each(F&& f) const {
        std::size_t left = size_;
        for (const std::unique_ptr<T[]>& c : chunks_) {
            const std::size_t k = left < chunk ? left : chunk;
            for (std::size_t i = 0; i < k; ++i)
                f(c[i]);
            left -= k;
        }
    }

  private:
    static constexpr std::size_t chunk = 256;
    void new_chunk() {
        chunks_.emplace_back(new T[chunk]);
        next_ = chunks_.back().get();
        left_ = chunk;
    }
    void reset() {
        chunks_.clear();
        next_ = nullptr;
        left_ = size_ = 0;
    }
    std::vector<std::unique_ptr<T[]>> chunks_;
    T* next_ = nullptr;
    std::size_t left_ = 0, size_ = 0;
};

/// The output of all meshed leaves, in leaf order (chunks: no reallocation of the records).
///
/// The polygons' edges along a leaf's side inside the domain are met again, reversed, in the
/// polygon of the same site in the leaf beyond (both read the side's envelope: segments.hpp),
/// and cancel in assemble_cells. They are cancelled here instead, as the leaves come in: such
/// an edge waits in `pending` until its reverse arrives (leaves come in depth-first order, so
/// most neighbours follow soon), and only the edges that do not cancel are stored, as chains
/// of the polygons' points. A one-field leaf inside its cell stores nothing (random
/// anisotropic n = 10^4: the polygons were 71 of the 306 MB at the peak). assemble_cells
/// cancels what is left as before: only pairs of opposite edges of one site with the same
/// end points go here, so every edge's net count, and so every ring, is the same.
struct MeshedLeaves {
    struct Polygon {
        int site = 0;
        PointRuns::Run pts; ///< counter-clockwise
        bool closed = true; ///< the last point joins the first (a whole polygon), or a chain
    };
    struct Arc {
        std::array<int, 2> sites{0, 0}; ///< ascending
        PointRuns::Run pts;
    };
    PointRuns polygon_points, arc_points;
    Chunks<Polygon> polygons;
    Chunks<Arc> arcs;
    std::vector<std::pair<std::size_t, Vertex>> vertices; ///< (leaf, the leaf's vertex)
    std::vector<ExactIncidence> incidences;
    long exact_searches = 0;
    /// The domain (xmin, xmax, ymin, ymax): edges on its boundary have nothing beyond.
    std::array<double, 4> domain{0, 0, 0, 0};

    /// Appends leaf `leaf`'s output (leaves are added in order); `o` is left empty. `box`:
    /// the leaf's box, whose sides inside the domain are shared with the leaves beyond.
    void add(std::size_t leaf, const Box& box, LeafOutput& o);
    /// After the last leaf: the side edges whose reverse never came (ties along a side, an
    /// unmeshed neighbour) go into `polygons` as chains of two points.
    void finish();
    void clear() {
        const std::array<double, 4> d = domain;
        *this = MeshedLeaves{};
        domain = d;
    }
    void release_polygons() {
        polygons = Chunks<Polygon>();
        polygon_points.clear();
    }
    void release_arcs() {
        arcs = Chunks<Arc>();
        arc_points.clear();
    }

    /// Side edges waiting for their reverse: an open-addressing table (linear probing) of
    /// (site, lo, hi) -> net count (+1 per lo -> hi, -1 per hi -> lo), ends by their bits
    /// (-0 as +0), lo < hi. (std::unordered_map's node per edge cost 2% of the run time.)
    class SideEdges {
      public:
        struct Slot {
            std::uint64_t lo[2], hi[2];
            int site; ///< -1: empty
            int net;
        };
        /// Adds to the table, room made for `more` edges up front: the table's fields in
        /// locals while it lives (read from the table at each edge, the stores to the slots
        /// may have changed them), its count stored back when it goes.
        class Adder {
          public:
            Adder(SideEdges& t, std::size_t more);
            ~Adder() { t_.count_ = count_; }
            Adder(const Adder&) = delete;
            Adder& operator=(const Adder&) = delete;
            /// Adds `dir` to the edge's count; an edge whose count comes to 0 is removed.
            void add(int site, const std::uint64_t lo[2], const std::uint64_t hi[2], int dir);

          private:
            SideEdges& t_;
            Slot* slots_;
            std::size_t mask_, count_;
            unsigned shift_;
        };
        /// The edges left with a nonzero count, sorted by (site, lo, hi); empties the table.
        std::vector<Slot> take();

      private:
        void reserve(std::size_t more); ///< room for `more` edges (Adder does not grow it)
        void grow();
        std::vector<Slot> slots_;
        std::size_t count_ = 0;
        std::size_t mask_ = std::size_t(-1); ///< slots_.size() - 1
        unsigned shift_ = 0;                 ///< 64 - log2 slots_.size(): the hash's top bits
    };
    SideEdges pending;

  private:
    std::vector<std::uint32_t> stored_scratch_;
};

/// Both functions have a fast path where the input allows it, beside the general one: a
/// cell's rings traced as disjoint cycles (cycle_rings) where every point starts and ends one
/// edge at most, the edges sorted by a counting sort where no two compare equivalent. The
/// result is the same either way; `general` takes the general path always (general_rings;
/// std::sort), for the test that compares the two (tests/src/cells_paths_test.cpp).
enum class AssemblyPath { fast, general };

std::vector<Cell> assemble_cells(const MeshedLeaves& leaves, std::size_t sites,
                                 AssemblyPath path = AssemblyPath::fast);

/// The edges sorted by (pair, first point). With `to_out` (the sites' labels in the output:
/// a permutation) they may come sorted by the pairs as it labels them instead (sites
/// ascending), their own labels unchanged: where that order is the one order of them (no
/// two edges of one pair from one point, no NaN), which *in_output_order says.
std::vector<Edge> assemble_edges(const MeshedLeaves& leaves, const std::vector<Vertex>& vertices,
                                 AssemblyPath path = AssemblyPath::fast,
                                 const std::vector<int>* to_out = nullptr,
                                 bool* in_output_order = nullptr);

double ring_area(const Ring& r); ///< signed (positive for counter-clockwise)

} // namespace algvor
