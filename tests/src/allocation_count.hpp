// Counts the heap blocks that a test makes and frees, by replacing the global operator new and
// delete (size_t and sized forms) of the executable that includes it: include it from one
// source file only (the test's own). Tracked only inside a Track scope: n_news blocks made,
// n_live still held, bad_frees freed with another size than they were made with; at most
// max_live blocks held at once are followed.
#pragma once

#include <cstdlib>
#include <new>

namespace allocation_count {

struct Block {
    void* p;
    std::size_t bytes;
};
constexpr int max_live = 256;
inline bool tracking = false;
inline Block live[max_live];
inline int n_live = 0, n_news = 0, bad_frees = 0;

struct Track {
    Track() {
        n_live = n_news = bad_frees = 0;
        tracking = true;
    }
    ~Track() { tracking = false; }
};

inline void* take(std::size_t n) {
    void* p = std::malloc(n ? n : 1);
    if (!p)
        throw std::bad_alloc();
    if (tracking && n_live < max_live) {
        live[n_live++] = {p, n};
        ++n_news;
    }
    return p;
}
inline void give(void* p, std::size_t n, bool sized) {
    if (tracking && p) {
        int i = 0;
        while (i < n_live && live[i].p != p)
            ++i;
        if (i < n_live) { // (not ours: made before Track)
            if (sized && live[i].bytes != n)
                ++bad_frees; // freed with another size than it was made with
            live[i] = live[--n_live];
        }
    }
    std::free(p);
}

} // namespace allocation_count

void* operator new(std::size_t n) {
    return allocation_count::take(n);
}
void operator delete(void* p) noexcept {
    allocation_count::give(p, 0, false);
}
void operator delete(void* p, std::size_t n) noexcept {
    allocation_count::give(p, n, true);
}
