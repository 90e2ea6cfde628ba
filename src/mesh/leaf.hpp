// Certified analysis of one leaf of the subdivision (DESIGN.md, "Per-leaf meshing").
//
// Contract
// - `analyze_leaf` takes a box and the patches of its active fields and decides whether the
//   configuration inside is proved simple:
//   * one field: the box lies in one cell;
//   * fields whose difference with another has a certain sign on the box are dropped (they are
//     never minimal there); with a `vertex_ladder` (the last box size), so are fields left
//     beyond three that lie above the envelope of the others, shown on sub-boxes that each
//     have one field certainly below (a near-degenerate quadruple's fourth field);
//   * two or three fields: every bisector b = f_a - f_b that may vanish in the box has a
//     partial derivative of certain sign (it is a graph over one axis: no loops, no
//     singular points), its crossings with the four sides are isolated (no cluster), and,
//     for three fields, the common zero of b_ab and b_ac in the box is proved unique by the
//     Krawczyk test or proved absent. With `grown_vertex_test` (explicit fields, boxes at
//     the size limit), a test that fails is retried on the box grown by a quarter of each
//     side: a vertex next to the boundary is then proved inside or outside the box. With a
//     `vertex_ladder`, a test that doubles leave undecided (on the box and the grown box) is
//     redone on Arb balls at rising precision: proved there, the vertex's certificate is
//     `ball`; when precision does not decide either (a Jacobian that varies too much over
//     the box: bisectors at a small angle), the test runs on sub-boxes in doubles.
//   It returns false when it cannot prove that: the caller splits the box (or, at eps, marks
//   the leaf for the fallback).
// - On success the LeafMesh holds the bisectors' zeros on the sides (certified intervals),
//   their pairing into arcs along each bisector's graph axis, and the vertex. Which arcs are
//   Voronoi edges is decided later, against the lower envelope on the sides (segments.hpp).
#pragma once

#include "algebra/bernstein/patch.hpp"
#include "certify/ladder/ladder.hpp"
#include "src/diagram/diagram.hpp"
#include "src/fields/field.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <memory>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace algvor {

/// Where the blocks of SharedBlock::fill come from: each on its own (operator new), or carved
/// from the chunk of a LeafArena. A block's header is two 32-bit words: the count of lists
/// holding a share, then its size in bytes, or, for a block carved from a chunk, arena_bit and
/// its offset from the chunk's start. A chunk's header is the count of its blocks alive (plus
/// one while its arena carves from it) and its size: the last of them to go frees it.
namespace leaf_blocks {
inline constexpr std::uint32_t arena_bit = 0x80000000u;
inline void free_block(unsigned char* block, std::uint32_t word) {
    if (!(word & arena_bit)) {
        ::operator delete(block, std::size_t(word));
        return;
    }
    unsigned char* chunk = block - (word & ~arena_bit);
    std::uint32_t* head = reinterpret_cast<std::uint32_t*>(chunk);
    if (--head[0] == 0)
        ::operator delete(chunk, std::size_t(head[1]));
}
} // namespace leaf_blocks

/// The leaves' lists of bisector data: the parts of std::vector's interface that the
/// analysis and the meshing use, in 16 bytes (a pointer and two 32-bit counts) instead of 24.
/// A diagram holds millions of leaves, all alive between the subdivision and the meshing,
/// with three of these each (random anisotropic n = 10^5: 2.3M leaves).
///
/// A list either owns its block (capacity cap_) or holds a share of a block made for several
/// lists at once (SharedBlock::fill, below: a leaf's pairs, zeros and arcs in one allocation,
/// one free instead of three). A shared list has no spare room (its capacity is its size): it
/// is copied into a block of its own when it grows, and the block is freed when the last list
/// holding a share of it lets go (destroyed, cleared, assigned, grown, or moved from into one
/// that then does), in whatever order; each list reads only its own part of the block. The
/// count of holders is a plain integer: the lists of one block stay in one thread.
template <class T> class LeafList {
  public:
    using value_type = T;
    LeafList() = default;
    LeafList(const LeafList& o) { assign(o.begin(), o.end()); }
    LeafList(LeafList&& o) noexcept : p_(o.p_), n_(o.n_), cap_(o.cap_) {
        o.p_ = nullptr;
        o.n_ = o.cap_ = 0;
    }
    ~LeafList() { release(); }
    LeafList& operator=(const LeafList& o) {
        if (this != &o)
            assign(o.begin(), o.end());
        return *this;
    }
    LeafList& operator=(LeafList&& o) noexcept {
        if (this != &o) {
            release();
            p_ = o.p_, n_ = o.n_, cap_ = o.cap_;
            o.p_ = nullptr;
            o.n_ = o.cap_ = 0;
        }
        return *this;
    }
    LeafList& operator=(const std::vector<T>& v) {
        assign(v.begin(), v.end());
        return *this;
    }

    std::size_t size() const { return n_; }
    std::size_t capacity() const { return shared() ? n_ : cap_; }
    bool empty() const { return n_ == 0; }
    T* data() { return p_; }
    const T* data() const { return p_; }
    T* begin() { return p_; }
    T* end() { return p_ + n_; }
    const T* begin() const { return p_; }
    const T* end() const { return p_ + n_; }
    T& operator[](std::size_t i) { return p_[i]; }
    const T& operator[](std::size_t i) const { return p_[i]; }
    T& front() { return p_[0]; }
    const T& front() const { return p_[0]; }
    T& back() { return p_[n_ - 1]; }
    const T& back() const { return p_[n_ - 1]; }

    void reserve(std::size_t n) {
        if (n <= capacity())
            return;
        T* q = allocate(n);
        for (std::uint32_t i = 0; i < n_; ++i) {
            new (q + i) T(std::move(p_[i]));
            p_[i].~T();
        }
        deallocate();
        p_ = q;
        cap_ = std::uint32_t(n);
    }
    void push_back(const T& v) {
        if (n_ == capacity()) {
            const T copy = v; // v may live in this list
            reserve(n_ ? 2 * std::size_t(n_) : 1);
            new (p_ + n_) T(copy);
        } else {
            new (p_ + n_) T(v);
        }
        ++n_;
    }
    /// Appends T() in place and returns it (no copy of a T with a shared_ptr to count).
    T& emplace_back() {
        if (n_ == capacity())
            reserve(n_ ? 2 * std::size_t(n_) : 1);
        return *new (p_ + n_++) T();
    }
    void clear() {
        for (std::uint32_t i = 0; i < n_; ++i)
            p_[i].~T();
        n_ = 0;
        // A share has no room to keep: let go of it (compute.cpp's drop skips lists of no
        // capacity, so a cleared share would keep the whole block alive with the leaf).
        if (shared()) {
            deallocate();
            p_ = nullptr;
            cap_ = 0;
        }
    }
    /// Replaces the contents (exact size: no spare room).
    template <class It> void assign(It first, It last) {
        clear();
        const std::size_t n = std::size_t(std::distance(first, last));
        if (n > capacity()) {
            // A new block, nothing to move into it (reserve would move the cleared elements).
            T* q = allocate(n);
            deallocate();
            p_ = q;
            cap_ = std::uint32_t(n);
        }
        for (; first != last; ++first)
            new (p_ + n_++) T(*first);
    }

  private:
    template <class A, class B, class C> friend class SharedBlock;
    // cap_ of a shared list: this bit, and the offset of p_ from the block's start in bytes.
    static constexpr std::uint32_t shared_bit = 0x80000000u;
    bool shared() const { return (cap_ & shared_bit) != 0; }
    void release() {
        clear();
        deallocate();
        p_ = nullptr;
        cap_ = 0;
    }
    static T* allocate(std::size_t n) {
        if (n >= shared_bit)
            throw std::length_error("LeafList: too many elements");
        return static_cast<T*>(::operator new(n * sizeof(T)));
    }
    // With the size: jemalloc (the executables' allocator) frees a block of known size without
    // looking it up (random point n = 800: 346M -> 334M instructions; its free without the
    // size, about 44 instructions a call, had been 4.5% of them). Not called for no block (the
    // lists of most moved-from leaves). A share: the block's count of holders goes down, and
    // the last one frees it (its size in its header).
    void deallocate() {
        if (shared()) {
            unsigned char* block = reinterpret_cast<unsigned char*>(p_) - (cap_ & ~shared_bit);
            std::uint32_t* head = reinterpret_cast<std::uint32_t*>(block);
            if (--head[0] == 0)
                leaf_blocks::free_block(block, head[1]);
        } else if (p_) {
            ::operator delete(p_, std::size_t(cap_) * sizeof(T));
        }
    }
    T* p_ = nullptr;
    std::uint32_t n_ = 0, cap_ = 0;
};

/// Chunks of 32 KiB from which SharedBlock::fill carves the blocks of many leaves in order
/// (the subdivision's leaves: random point n = 800 made 8712 blocks of 100 to 300 bytes, an
/// allocation and a free each, about 190 instructions a leaf). A chunk is freed when its last
/// block is, whatever becomes of the arena (the leaves outlive it); the meshing frees the
/// leaves' blocks in the order they were made, so the chunks go one by one behind it, as the
/// blocks did. Not copied; one thread.
class LeafArena {
  public:
    LeafArena() = default;
    LeafArena(const LeafArena&) = delete;
    LeafArena& operator=(const LeafArena&) = delete;
    ~LeafArena() { let_go(); }

    /// A block of `bytes` (a multiple of 8) and the header word that says where it lies; or
    /// nullptr for a block too large for a chunk (the caller makes one of its own).
    unsigned char* carve(std::size_t bytes, std::uint32_t& word) {
        if (bytes > chunk_bytes / 8)
            return nullptr;
        if (chunk_ == nullptr || used_ + bytes > chunk_bytes) {
            let_go();
            chunk_ = static_cast<unsigned char*>(::operator new(chunk_bytes));
            std::uint32_t* head = reinterpret_cast<std::uint32_t*>(chunk_);
            head[0] = 1; // the arena's own hold
            head[1] = std::uint32_t(chunk_bytes);
            used_ = header;
        }
        unsigned char* block = chunk_ + used_;
        word = leaf_blocks::arena_bit | std::uint32_t(used_);
        used_ += bytes;
        ++reinterpret_cast<std::uint32_t*>(chunk_)[0];
        return block;
    }

  private:
    static constexpr std::size_t chunk_bytes = 32768, header = 8;
    void let_go() {
        if (chunk_ == nullptr)
            return;
        std::uint32_t* head = reinterpret_cast<std::uint32_t*>(chunk_);
        if (--head[0] == 0)
            ::operator delete(chunk_, std::size_t(head[1]));
        chunk_ = nullptr;
    }
    unsigned char* chunk_ = nullptr;
    std::size_t used_ = 0;
};

/// One allocation for three lists (a leaf's pairs, zeros and arcs): `fill` replaces the
/// lists' contents with the given elements, moved into one block of a header (the count of
/// lists holding a share, the block's size) and the three parts, each list then holding a
/// share of it (LeafList). Lists left empty hold no share. An element given as another type
/// S than the list's T is made as T() and then by s.make(t) (a T with members to count, such
/// as LeafPair's shared_ptr, made in place from plain data). With an `arena`, the block is
/// carved from its chunk (LeafArena).
template <class A, class B, class C> class SharedBlock {
  public:
    template <class SA, class SB, class SC>
    [[gnu::always_inline]] static void fill(LeafList<A>& la, SA* a, std::size_t na,
                                            LeafList<B>& lb, SB* b, std::size_t nb,
                                            LeafList<C>& lc, SC* c, std::size_t nc,
                                            LeafArena* arena = nullptr) {
        static_assert(alignof(A) <= header && alignof(B) <= header && alignof(C) <= header);
        if (la.p_)
            la.release();
        if (lb.p_)
            lb.release();
        if (lc.p_)
            lc.release();
        const std::size_t oa = header, ob = round(oa + na * sizeof(A)),
                          oc = round(ob + nb * sizeof(B)), bytes = round(oc + nc * sizeof(C));
        const std::uint32_t holders = std::uint32_t(na > 0) + (nb > 0) + (nc > 0);
        if (holders == 0)
            return;
        if (bytes >= LeafList<A>::shared_bit)
            throw std::length_error("LeafList: too many elements");
        std::uint32_t word = std::uint32_t(bytes);
        unsigned char* block = arena ? arena->carve(bytes, word) : nullptr;
        if (block == nullptr) {
            block = static_cast<unsigned char*>(::operator new(bytes));
            word = std::uint32_t(bytes);
        }
        std::uint32_t* head = reinterpret_cast<std::uint32_t*>(block);
        head[0] = holders;
        head[1] = word;
        put(la, block, oa, a, na);
        put(lb, block, ob, b, nb);
        put(lc, block, oc, c, nc);
    }

  private:
    static constexpr std::size_t header = 8;
    static std::size_t round(std::size_t n) { return (n + header - 1) & ~(header - 1); }
    template <class T, class S>
    [[gnu::always_inline]] static void put(LeafList<T>& l, unsigned char* block,
                                           std::size_t off, S* v, std::size_t n) {
        if (n == 0)
            return;
        T* p = reinterpret_cast<T*>(block + off);
        for (std::size_t i = 0; i < n; ++i) {
            if constexpr (std::is_same_v<S, T>)
                new (p + i) T(std::move(v[i]));
            else
                v[i].make(*new (p + i) T());
        }
        l.p_ = p;
        l.n_ = std::uint32_t(n);
        l.cap_ = LeafList<T>::shared_bit | std::uint32_t(off);
    }
};

/// A leaf's fields (site indices): the parts of std::vector<int>'s interface that the
/// subdivision, the analysis and the meshing use, in 16 bytes. Up to three sites are held in
/// place, more (a fallback or exact leaf's) in a block of their own of exactly that many:
/// nearly every leaf has three or fewer, and a block each was the last allocation of a leaf
/// (random point n = 800: compute_diagram 130.7M -> 128.7M instructions). Assigned whole
/// (no push_back): a leaf's fields are known when they are stored.
class LeafFields {
  public:
    using value_type = int;
    LeafFields() = default;
    LeafFields(const LeafFields& o) { assign(o.begin(), o.end()); }
    LeafFields(LeafFields&& o) noexcept : in_{o.in_[0], o.in_[1], o.in_[2]}, n_(o.n_) {
        o.n_ = 0;
    }
    /// (Implicit, as the vector it replaces is assigned: the subdivision's lists of fields.)
    LeafFields(const std::vector<int>& v) { assign(v.data(), v.data() + v.size()); }
    ~LeafFields() { clear(); }
    LeafFields& operator=(const LeafFields& o) {
        if (this != &o)
            assign(o.begin(), o.end());
        return *this;
    }
    LeafFields& operator=(LeafFields&& o) noexcept {
        if (this != &o) {
            clear();
            in_[0] = o.in_[0], in_[1] = o.in_[1], in_[2] = o.in_[2];
            n_ = o.n_;
            o.n_ = 0;
        }
        return *this;
    }

    std::size_t size() const { return n_; }
    bool empty() const { return n_ == 0; }
    const int* data() const { return n_ <= in_place ? in_ : block(); }
    const int* begin() const { return data(); }
    const int* end() const { return data() + n_; }
    const int& operator[](std::size_t i) const { return data()[i]; }
    const int& front() const { return data()[0]; }

    void clear() {
        if (n_ > in_place)
            ::operator delete(block(), std::size_t(n_) * sizeof(int));
        n_ = 0;
    }
    /// Replaces the contents ([first, last) may not lie in this list).
    void assign(const int* first, const int* last) {
        const std::size_t n = std::size_t(last - first);
        int* p = make(n);
        if (n > in_place) {
            std::copy(first, last, p);
            return;
        }
        // (Up to three in place, written out: std::copy called memmove for them, about 20
        // instructions a leaf.)
        if (n > 0)
            p[0] = first[0];
        if (n > 1)
            p[1] = first[1];
        if (n > 2)
            p[2] = first[2];
    }
    /// Replaces the contents by n times `site`.
    void assign(std::size_t n, int site) { std::fill_n(make(n), n, site); }

  private:
    static constexpr std::uint32_t in_place = 3;
    // Room for n sites, the old ones gone.
    int* make(std::size_t n) {
        clear();
        if (n >= std::size_t(1) << 31)
            throw std::length_error("LeafFields: too many sites");
        int* p = in_;
        if (n > in_place) {
            p = static_cast<int*>(::operator new(n * sizeof(int)));
            std::memcpy(in_, &p, sizeof p);
        }
        n_ = std::uint32_t(n);
        return p;
    }
    // Beyond in_place, the block's address is in the first 8 bytes of in_ (its bytes copied
    // there: those ints are then no sites).
    int* block() const {
        int* p;
        std::memcpy(&p, in_, sizeof p);
        return p;
    }
    alignas(int*) int in_[in_place] = {};
    std::uint32_t n_ = 0;
};
static_assert(sizeof(LeafFields) == 16);

/// Sides of a box in counter-clockwise order.
enum Side : int { bottom = 0, right = 1, top = 2, left = 3 };

struct LeafPair {
    int a = 0, b = 0;       ///< indices into LeafMesh::fields, a < b
    int axis = 0;           ///< the bisector is a graph over this axis (0: y = g(x))
    /// Tracked through range and gradient enclosures (an implicit field takes part): finer
    /// slopes come from enclose_difference on sub-boxes (fields/difference.hpp); otherwise
    /// from the partial derivative patches of the bisector over the box. (Here, not after
    /// slope_width: 40 bytes a pair, not 48.)
    bool enclosures = false;
    /// Bit fa set: two fields of one linear family (Field::affine) whose difference, exactly
    /// da x + db y + dc, has its coefficient along the free axis 1 - fa of certain sign, so
    /// that it vanishes at most once on any line x_fa = c: on each side with fixed axis fa the
    /// pair has at most one zero (the leaf's, where it lists one), and the meshing matches a
    /// certified transition of the pair on that side with it without comparing positions.
    unsigned char single_crossing = 0;
    double slope_width = 0; ///< width of the enclosure of g' over the box
    /// Those patches (d/dx, d/dy), kept only for a curved bisector, whose arcs the meshing
    /// refines: a linear one's slope is known to rounding (two patches per pair were a fifth
    /// of the peak memory on point scenes). Where they are not kept and still needed, the
    /// meshing remakes them from the fields (slower: exact conversion above degree 2).
    std::shared_ptr<const std::array<Patch, 2>> derivatives;
};

struct LeafZero {
    int pair = 0;              ///< index into LeafMesh::pairs
    int side = 0;              ///< Side
    double u_lo = 0, u_hi = 0; ///< enclosure of the coordinate along the side's free axis
};

struct LeafArc {
    int pair = 0;
    int z0 = 0;  ///< a zero
    int z1 = -1; ///< another zero, or -1: the vertex
};

/// 152 bytes (192 with std::vector lists and the flags apart): all leaves are alive at once,
/// and the vector of them is copied as it grows in the subdivision.
struct LeafMesh {
    Box box;
    LeafFields fields;         ///< site indices of the fields that may be minimal here
    LeafList<LeafPair> pairs;  ///< bisectors that vanish somewhere in the box
    LeafList<LeafZero> zeros;
    LeafList<LeafArc> arcs; ///< candidate arcs; halves at the vertex are listed apart
    Point2 vertex{0, 0};
    bool has_vertex = false;
    bool fallback = false; ///< not proved simple at the size limit (see mesh_leaf)
    bool exact = false;    ///< meshed exactly in rationals (one family of linear bisectors)
    /// The vertex's uniqueness was proved on Arb balls (certificate `ball`), not in doubles.
    bool ball_vertex = false;
    /// A pair of fields tied along one of the box's sides that the leaf told apart off that
    /// side (sign_off_tied_side, leaf.cpp: the larger one is dropped), the first such pair,
    /// or {-1, -1}. On the domain's boundary no leaf beyond sees the dropped field: this is
    /// how its edge along the side is found (segments.hpp, boundary_tie_arcs).
    std::array<int, 2> side_tie{-1, -1};
};

/// The certification ladder for the signs that the double patches cannot decide because of
/// their radius (certify/ladder/ladder.hpp): pairwise differences (dominance) and the partial
/// derivatives of the bisectors (graph test), redone from the fields' exact polynomials.
struct LeafLadder {
    const FieldSet* fields = nullptr;
    LadderOptions options;
    LadderCounts* counts = nullptr;
};

/// `fields` are site indices into `fs`, `patches[k]` the patch of fields[k] over `box`.
/// On success fills `out` (dominated fields removed) and returns true.
/// `vertex_ladder`, given at the last box size (before the fallback): where the double
/// Krawczyk test (and its retry on the grown box) leaves a vertex of three explicit fields
/// undecided, the same test is redone on Arb balls from the fields' exact polynomials at
/// rising precision (certify/ladder/ball_krawczyk.hpp; its decisions counted in
/// vertex_ladder->counts); a vertex proved there has `ball_vertex`; then on sub-boxes (up to
/// 256, doubles). More than three explicit fields left: the sub-box dominance test above
/// (doubles, not counted). Null: none of these.
bool analyze_leaf(const Box& box, const std::vector<int>& fields,
                  const std::vector<const Patch*>& patches, const FieldSet& fs, LeafMesh& out,
                  const LeafLadder* ladder = nullptr, bool grown_vertex_test = false,
                  const LeafLadder* vertex_ladder = nullptr);

/// analyze_leaf's two paths on their own, for the test that holds them to the same leaves
/// (tests/src/leaf_paths_test.cpp). analyze_leaf is `linear`, then `general` where that
/// answers LinearLeaf::general.
namespace leaf_paths {
/// The closed form for two or three explicit fields of one linear family: the leaf proved
/// (true), to be split (false), or `general`: not its case, or one that it leaves to the
/// general path (`out` is then to be reset; nothing was counted). `ladder`: analyze_leaf's
/// ladder is given (a sign undecided in doubles is then the general path's).
enum class LinearLeaf { proved, split, general };
LinearLeaf linear(const Box& box, const std::vector<int>& fields,
                  const std::vector<const Patch*>& patches, const FieldSet& fs, LeafMesh& out,
                  bool ladder);
/// The general path, on any leaf (analyze_leaf's arguments).
bool general(const Box& box, const std::vector<int>& fields,
             const std::vector<const Patch*>& patches, const FieldSet& fs, LeafMesh& out,
             const LeafLadder* ladder, bool grown_vertex_test, const LeafLadder* vertex_ladder);
} // namespace leaf_paths

/// The closed form (leaf_paths::linear) from the signs sgn[i][j] (i < j) =
/// sign_of_affine_difference of the patches of fields[i] and fields[j] instead of the
/// patches, the fields (two or three) of one linear family (Field::affine) with 2-variable
/// polynomial patches (points, power sites): the subdivision's pairwise test has those signs,
/// for fields whose patches it has not split yet. `proved`: `out` is the leaf that analyze_leaf
/// makes; `split`: analyze_leaf returns false; `general`: analyze_leaf with the patches
/// decides. `ladder`: analyze_leaf is given one. Throws std::logic_error unless there are two
/// or three fields (the family is the caller's to check).
leaf_paths::LinearLeaf linear_leaf(const Box& box, const std::vector<int>& fields,
                                   const Sign (*sgn)[3], const FieldSet& fs, LeafMesh& out,
                                   bool ladder, LeafArena* arena = nullptr);

} // namespace algvor
