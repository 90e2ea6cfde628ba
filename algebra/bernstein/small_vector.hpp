// Coefficient storage with an inline buffer: the grids of low degree never touch the heap.
//
// Contract
// - `SmallVector<T, N>` holds a sequence of trivially copyable T with the parts of the
//   std::vector interface that grids use (size, resize, data, iterators, indexing, equality,
//   assignment from a std::vector or a braced list). Up to N elements live inside the object;
//   more go to one heap block, which is kept when the size shrinks (like a vector's capacity).
// - Copies and moves copy the elements (a move steals a heap block, so large grids still move
//   in O(1)); resize value-initialises only the elements it adds.
// - Why: a degree-(2,2) patch has 9 coefficients, and a diagram builds and drops millions of
//   such patches (splits, differences, derivatives, sides); with std::vector each one cost a
//   malloc and a free, about a third of the run time (measured with callgrind).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace algvor {

template <class T, std::size_t N> class SmallVector {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
    static_assert(N > 0);

  public:
    using value_type = T;
    using size_type = std::size_t;
    using iterator = T*;
    using const_iterator = const T*;

    SmallVector() = default;
    explicit SmallVector(size_type n) { resize(n); }
    SmallVector(std::initializer_list<T> l) { assign(l.begin(), l.end()); }
    SmallVector(const std::vector<T>& v) { assign(v.data(), v.data() + v.size()); }
    SmallVector(const SmallVector& o) { assign(o.begin(), o.end()); }
    SmallVector(SmallVector&& o) noexcept { take(o); }
    ~SmallVector() { release(); }

    SmallVector& operator=(const SmallVector& o) {
        if (this != &o)
            assign(o.begin(), o.end());
        return *this;
    }
    SmallVector& operator=(SmallVector&& o) noexcept {
        if (this != &o) {
            release();
            take(o);
        }
        return *this;
    }
    SmallVector& operator=(std::initializer_list<T> l) {
        assign(l.begin(), l.end());
        return *this;
    }
    SmallVector& operator=(const std::vector<T>& v) {
        assign(v.data(), v.data() + v.size());
        return *this;
    }

    size_type size() const { return size_; }
    bool empty() const { return size_ == 0; }
    T* data() { return ptr(); }
    const T* data() const { return ptr(); }
    T* begin() { return ptr(); }
    T* end() { return ptr() + size_; }
    const T* begin() const { return ptr(); }
    const T* end() const { return ptr() + size_; }
    T& operator[](size_type i) { return ptr()[i]; }
    const T& operator[](size_type i) const { return ptr()[i]; }
    T& front() { return ptr()[0]; }
    const T& front() const { return ptr()[0]; }
    T& back() { return ptr()[size_ - 1]; }
    const T& back() const { return ptr()[size_ - 1]; }

    void resize(size_type n) {
        reserve(n);
        if (n > size_)
            std::fill(ptr() + size_, ptr() + n, T{});
        size_ = std::uint32_t(n);
    }
    void reserve(size_type n) {
        if (n <= capacity())
            return;
        if (n > UINT32_MAX)
            throw std::length_error("SmallVector: too many elements");
        T* p = static_cast<T*>(std::malloc(n * sizeof(T)));
        if (!p)
            throw std::bad_alloc();
        if (size_)
            std::memcpy(static_cast<void*>(p), ptr(), size_ * sizeof(T));
        release();
        heap_ = p;
        cap_ = std::uint32_t(n);
    }
    void push_back(const T& v) {
        if (size_ == capacity()) [[unlikely]] {
            grow_and_push(v);
            return;
        }
        ptr()[size_++] = v;
    }
    void pop_back() { --size_; }
    void clear() { size_ = 0; }
    void assign(const T* first, const T* last) {
        const size_type n = size_type(last - first);
        if (n > capacity()) {
            release();
            size_ = 0;
            reserve(n);
        }
        if (n == N) // a full inline-sized block (a quadratic patch): a fixed-size copy
            std::memmove(static_cast<void*>(ptr()), first, N * sizeof(T));
        else if (n)
            std::memmove(static_cast<void*>(ptr()), first, n * sizeof(T));
        size_ = std::uint32_t(n);
    }

    friend bool operator==(const SmallVector& a, const SmallVector& b) {
        return a.size_ == b.size_ && std::equal(a.begin(), a.end(), b.begin());
    }

  private:
    // push_back's rare case, out of line so that its common one inlines.
    [[gnu::noinline]] void grow_and_push(const T& v) {
        const T copy = v; // v may live in this vector
        reserve(2 * capacity());
        ptr()[size_++] = copy;
    }
    size_type capacity() const { return heap_ ? cap_ : N; }
    T* ptr() { return heap_ ? heap_ : reinterpret_cast<T*>(raw_); }
    const T* ptr() const { return heap_ ? heap_ : reinterpret_cast<const T*>(raw_); }
    void release() {
        if (!heap_)
            return; // the usual case: no call into the allocator
        std::free(heap_);
        heap_ = nullptr;
        cap_ = 0;
    }
    // Precondition: this holds no heap block.
    void take(SmallVector& o) {
        size_ = o.size_;
        if (o.heap_) {
            heap_ = o.heap_;
            cap_ = o.cap_;
            o.heap_ = nullptr;
            o.cap_ = 0;
        } else if (size_) {
            std::memcpy(raw_, o.raw_, size_ * sizeof(T));
        }
        o.size_ = 0;
    }

    T* heap_ = nullptr;
    std::uint32_t size_ = 0;
    std::uint32_t cap_ = 0;
    // Raw bytes, not T[N]: T's default member initialisers would run on every construction.
    alignas(T) unsigned char raw_[N * sizeof(T)];
};

} // namespace algvor
