/**
 * @file tqMemory.h
 * @brief Memory helpers for the large arrays of the method's steps.
 *
 * A million-triangle mesh touches hundreds of megabytes of fresh memory, and with 4 KiB pages the
 * page faults alone cost as much as some of the steps. The steps' large arrays are LargeVectors:
 * their memory comes from AllocateLarge, in mappings of their own in transparent huge pages, which
 * a LargeBlockScope (one per conversion) reuses from step to step. AdviseHugePages asks the kernel
 * to back a range with huge pages (Linux madvise; elsewhere, and below a few megabytes, it does
 * nothing). PrepareForWriting also maps the whole range (from 16 pages on) at once
 * (MADV_POPULATE_WRITE, Linux 5.14 and later; ignored elsewhere): one system call instead of a
 * fault per page. Only for ranges that are about to be written in full (it commits the memory).
 * ReserveLarge and AssignLarge size a vector that way before it is written; IdBuffer is a
 * growable id array that the VTK face hands to VTK without a copy. ReleaseFreePages gives the
 * heap's free pages back to the system between the steps of a large conversion.
 */
#ifndef tqMemory_h
#define tqMemory_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "vtkType.h"                // for vtkIdType

#include <algorithm> // for std::copy, std::max
#include <cstddef>   // for std::size_t
#include <vector>    // for ReserveLarge, AssignLarge

namespace tritoquad
{

TRITOQUADFILTERS_EXPORT void AdviseHugePages(void* data, std::size_t bytes);
TRITOQUADFILTERS_EXPORT void PrepareForWriting(void* data, std::size_t bytes);

/**
 * Room for `bytes` in a mapping of its own that starts on a huge page and is advised for huge
 * pages over its whole length (Linux; elsewhere, and below LargeAllocationBytes, std::malloc).
 * The mapping's last part is rounded up to a whole huge page when that adds at most a sixteenth
 * to it, so that the array's end is in huge pages too; otherwise it stays in small pages (no more
 * memory than asked for: the huge page of an array's end is committed whole once written, and up
 * to a quarter, as before 2026-12-25, Gmsh's meshes of 600 and 800 thousand triangles peaked at
 * 132 to 136 bytes per triangle, conforming, where they now peak at 124 to 128, their conversions
 * 2 to 6% slower; an eighth left the shuffled 800-thousand-triangle square at 136; at 1 and 4
 * million triangles the peak and the time are the same). malloc's blocks start anywhere in a huge
 * page, and where malloc serves a large array from its heap (once a process has freed a few large
 * blocks, below 32 MiB) the array lies in pages the heap had mapped as 4 KiB pages: on the virtual
 * machines we measure on, such a page costs about 0.5 ns a byte to write even when mapped at once
 * (4 MiB: 2.2 ms, 0.16 ms in huge pages), and a TLB miss on every gather. FreeLarge gives it back.
 * Throws std::bad_alloc when the memory is not there.
 */
TRITOQUADFILTERS_EXPORT void* AllocateLarge(std::size_t bytes);
/// Frees what AllocateLarge returned (nullptr: nothing); inside a LargeBlockScope its mapping is
/// kept for AllocateLarge to reuse.
TRITOQUADFILTERS_EXPORT void FreeLarge(void* data);

/**
 * While one is open (a conversion), the mappings FreeLarge frees are kept, joined where they touch,
 * and AllocateLarge reuses them (the smallest that holds a request, cut when larger): their pages
 * are mapped already, where a fresh mapping's are zeroed by the kernel on first write. A large
 * request that none holds unmaps those larger than a huge page first, so that they never add to
 * the peak of memory (the smaller ones stay for the blocks cut from huge pages,
 * MidSizeAllocationBytes); when the last scope closes they are unmapped: nothing stays with the
 * process.
 */
class TRITOQUADFILTERS_EXPORT LargeBlockScope
{
public:
  LargeBlockScope();
  ~LargeBlockScope();
  LargeBlockScope(const LargeBlockScope&) = delete;
  LargeBlockScope& operator=(const LargeBlockScope&) = delete;
};
/// The size from which AllocateLarge maps huge pages.
constexpr std::size_t LargeAllocationBytes = std::size_t(1) << 20;
/**
 * The size from which AllocateLarge, inside a LargeBlockScope, cuts its blocks below
 * LargeAllocationBytes from mappings of a huge page's length that the scope keeps (in a huge
 * page from an eighth of one on): one is mapped when none of the kept blocks of that length or
 * less has room, and its rest kept for the next; a larger kept block is never cut for them
 * (outside a scope, such a block comes from malloc). The steps' flags per triangle or per point are
 * such blocks (a byte each: under a megabyte at a million triangles). From malloc they lay in pages
 * fresh to the process, and on the virtual machines we measure on the first write to a fresh 4 KiB
 * page costs 4 to 9 microseconds even when the page was mapped at once (a small program: 64 MiB
 * mapped at once and written, 11 + 72 ms; faulted in page by page, 141 ms; in huge pages, 9 + 1.8
 * ms), against about 0.3 ms for a fresh huge page of 2 MiB. On Gmsh's million-triangle frontal
 * square the conforming conversion took 0.254-0.258 s with them from malloc, 0.240-0.244 s cut from
 * huge pages (pvpython, best of 8, three processes each); its peak memory went from 121 to 119 MB.
 */
constexpr std::size_t MidSizeAllocationBytes = std::size_t(1) << 16;
/**
 * The size from which AllocateLarge, inside a LargeBlockScope, takes a block below
 * MidSizeAllocationBytes from the scope's kept blocks when one has room (never mapping one for
 * it; otherwise malloc): the pages an earlier step's array freed there are the process's already,
 * where malloc's would add to the peak. On a small mesh every array is such a block (the speed
 * benchmark's 10-thousand-triangle grids: an output's quality arrays, its cells' ids and
 * connectivity, 40 KB each), and a conversion's peak went with where malloc put them: 90 to 137
 * bytes per triangle in repeated runs of the same row, now 60 to 100 (tritoquad_speed, Sequential
 * and STDThread, 10 runs of the benchmark: the worst of 7 conversions each); Gmsh's
 * 10-thousand-triangle squares and torus 89 to 127, now 62 to 94. From 100 thousand triangles on,
 * the same peaks and times.
 */
constexpr std::size_t SmallReuseAllocationBytes = std::size_t(1) << 14;

/// A std::allocator for the steps' large arrays: AllocateLarge's memory (see there).
template <typename T>
struct LargeAllocator
{
  using value_type = T;
  LargeAllocator() = default;
  template <typename U>
  LargeAllocator(const LargeAllocator<U>&) noexcept
  {
  }
  T* allocate(std::size_t n) { return static_cast<T*>(AllocateLarge(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) noexcept { FreeLarge(p); }
  template <typename U>
  bool operator==(const LargeAllocator<U>&) const noexcept
  {
    return true;
  }
  template <typename U>
  bool operator!=(const LargeAllocator<U>&) const noexcept
  {
    return false;
  }
};

/// A vector for the steps' large arrays (per triangle, half-edge, edge or point).
template <typename T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

/**
 * When the heap holds at least `atLeast` bytes in no allocation, give its free pages back to the
 * system (glibc's mallinfo2 and malloc_trim; elsewhere nothing). glibc serves a request from its
 * heap, not from a mapping of its own, when it is below a threshold that rises to the size of the
 * largest mapped block freed so far (up to 32 MiB): once a conversion has freed its first large
 * arrays, and in a process that converted a larger mesh before, the steps' arrays come from the
 * heap, and the pages an array freed there stay in the process while the next step's larger
 * arrays take fresh ones. Returning the pages when little is free costs more than it saves: the
 * next arrays then take fresh pages, where they would have reused those.
 */
TRITOQUADFILTERS_EXPORT void ReleaseFreePages(std::size_t atLeast);

/**
 * Ask for the cache line at p ahead of its use (GCC and Clang; elsewhere nothing). For gathers
 * through a permutation of a large array: a load that misses every cache costs hundreds of
 * nanoseconds in a virtual machine, and a loop that waits for each in turn is bound by them;
 * asked for PrefetchDistance iterations ahead, several are under way at once. Call it in the loop
 * itself: GCC 12 takes a function that does nothing but prefetch for a pure function, and drops
 * the calls to it as unused (a helper like that in the repair's queue loop compiled to nothing).
 */
inline void Prefetch(const void* p)
{
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}
/// How many iterations ahead a gather asks for its data (see Prefetch).
constexpr int PrefetchDistance = 16;

/// Room for n values in v, mapped at once; the values v holds are kept.
template <typename T, typename A>
void ReserveLarge(std::vector<T, A>& v, std::size_t n)
{
  if (v.capacity() < n)
  {
    std::vector<T, A> fresh;
    fresh.reserve(n);
    PrepareForWriting(fresh.data(), n * sizeof(T));
    fresh.insert(fresh.end(), v.begin(), v.end());
    v.swap(fresh);
  }
}

/// v becomes n copies of value, its room mapped at once when it has to grow.
template <typename T, typename A>
void AssignLarge(std::vector<T, A>& v, std::size_t n, const T& value)
{
  if (v.capacity() < n)
  {
    std::vector<T, A>().swap(v);
    v.reserve(n);
    PrepareForWriting(v.data(), n * sizeof(T));
  }
  v.assign(n, value);
}

/**
 * A growable array of ids in AllocateLarge's memory, so that the VTK face can hand it over to a
 * VTK array without a copy (vtkAOSDataArrayTemplate::SetArray with VTK_DATA_ARRAY_USER_DEFINED
 * and FreeLarge as its free function): on a million-cell output that copy, and the fresh pages it
 * needs, cost as much as building it.
 */
class TRITOQUADFILTERS_EXPORT IdBuffer
{
public:
  IdBuffer() = default;
  IdBuffer(const IdBuffer&) = delete;
  IdBuffer& operator=(const IdBuffer&) = delete;
  IdBuffer(IdBuffer&& other) noexcept;
  IdBuffer& operator=(IdBuffer&& other) noexcept;
  ~IdBuffer();

  /// Room for capacity ids, mapped at once (PrepareForWriting): for a buffer about to be filled
  /// to that size. Growing by push_back or append maps nothing ahead of the writes.
  void reserve(size_t capacity) { this->Grow(capacity, true); }
  /// Sized to size ids, its room mapped at once: for a caller about to write every id (those
  /// beyond the old size have no value until then).
  void resize_for_writing(size_t size)
  {
    this->Grow(size, true);
    this->Size = size;
  }
  void push_back(vtkIdType id)
  {
    if (this->Size == this->Capacity)
    {
      this->Grow(this->Capacity < 16 ? 16 : 2 * this->Capacity, false);
    }
    this->Data[this->Size++] = id;
  }
  void append(const vtkIdType* ids, size_t count)
  {
    if (this->Size + count > this->Capacity)
    {
      this->Grow(std::max(this->Size + count, 2 * this->Capacity), false);
    }
    std::copy(ids, ids + count, this->Data + this->Size);
    this->Size += count;
  }
  size_t size() const { return this->Size; }
  bool empty() const { return this->Size == 0; }
  vtkIdType& operator[](size_t i) { return this->Data[i]; }
  vtkIdType operator[](size_t i) const { return this->Data[i]; }
  const vtkIdType* begin() const { return this->Data; }
  const vtkIdType* end() const { return this->Data + this->Size; }
  /// Gives the memory up (the caller frees it with FreeLarge); the buffer is empty afterwards.
  vtkIdType* release();

private:
  // Reallocate for capacity ids; filling: the new room is about to be written in full.
  void Grow(size_t capacity, bool filling);

  vtkIdType* Data = nullptr;
  size_t Size = 0;
  size_t Capacity = 0;
};

} // namespace tritoquad

#endif
