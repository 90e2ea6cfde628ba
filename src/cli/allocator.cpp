// The allocator settings of algvor's executables (the command line and the experiments),
// compiled into each of them when they link jemalloc (CMake: ALGVOR_ALLOCATOR, README).
//
// jemalloc reads `malloc_conf` at its first allocation, before main. Transparent huge pages
// (2 MB) for its memory and its metadata: a diagram's memory is millions of small blocks
// (leaves, their fields and bisector data, segments, the output), first touched once each;
// on 4 KB pages every page was a fault and the page table outgrew the TLB. Random point
// n = 10^4, whole `algvor diagram` run: 20550 -> 2213 minor faults, 0.63 -> 0.45 s wall
// (glibc's malloc 0.63 s; jemalloc without huge pages 0.60 s). The kernel must allow them
// (/sys/kernel/mm/transparent_hugepage/enabled "madvise" or "always"); where it does not,
// jemalloc runs on 4 KB pages.
extern "C" {
extern const char* malloc_conf;
const char* malloc_conf = "thp:always,metadata_thp:always";
}
