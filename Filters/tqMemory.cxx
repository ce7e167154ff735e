#include "tqMemory.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h> // mallinfo2, malloc_trim
#endif
#ifdef __linux__
#include <sys/mman.h> // madvise
#include <unistd.h>   // sysconf
#endif

namespace tritoquad
{

#ifdef __linux__
namespace
{
constexpr std::uintptr_t HugePage = std::uintptr_t(1) << 21;

// madvise over the whole pages (of `page` bytes, a power of two) inside [data, data + bytes):
// it wants a page-aligned start. The advice may be refused; nothing depends on it.
void AdviseWholePages(void* data, std::size_t bytes, std::uintptr_t page, int advice)
{
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
  if (end > begin)
  {
    madvise(reinterpret_cast<void*>(begin), end - begin, advice);
  }
}
} // namespace
#endif

//------------------------------------------------------------------------------
void AdviseHugePages(void* data, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (data && bytes >= 2 * HugePage)
  {
    AdviseWholePages(data, bytes, HugePage, MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

//------------------------------------------------------------------------------
void PrepareForWriting(void* data, std::size_t bytes)
{
  AdviseHugePages(data, bytes);
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  // Map the whole pages of the range now, in one call: without huge pages a 4-million-triangle
  // run took a page fault per 4 KiB of fresh memory, each a trap to the hypervisor on a VM. From
  // 16 pages on, not only from a huge page on: below, the arrays of a 100-thousand-triangle mesh
  // were faulted in page by page, and its conversion took 12-14% longer (speed benchmark, grid
  // and Gmsh meshes of 100 thousand triangles: 0.049-0.050 s against 0.057-0.058 s).
  static const std::uintptr_t Page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  if (data && bytes >= 16 * Page)
  {
    AdviseWholePages(data, bytes, Page, MADV_POPULATE_WRITE);
  }
#endif
}

//------------------------------------------------------------------------------
namespace
{
// AllocateLarge's header, at the start of its block: where the mapping starts and its length
// (0: the block is from malloc). The data starts HeaderBytes after it, so that in a mapping it
// stays aligned to cache lines (a block from malloc is aligned to 16 bytes only).
struct LargeHeader
{
  void* Start;
  std::size_t Length;
};
constexpr std::size_t HeaderBytes = 64;

void* DataOf(LargeHeader* header)
{
  return reinterpret_cast<unsigned char*>(header) + HeaderBytes;
}

#if defined(__linux__)
// The mappings FreeLarge gave back while a LargeBlockScope is open, for AllocateLarge to reuse:
// their pages are mapped and in huge pages already, where a fresh mapping's pages are zeroed by
// the kernel when first written (Gmsh's million-triangle square, conforming: about 230 MB of
// arrays one after the other, of which about 100 MB came from the cache before the blocks were
// joined). Neighbouring blocks are joined (the kernel maps one after the
// other down the address space), so that a later, larger array can take them together. A large
// request they cannot serve unmaps those larger than a huge page before mapping afresh: held on,
// they would add to the conversion's peak of memory (the smaller ones, a few megabytes at most,
// serve the blocks cut from huge pages: MidSizeAllocationBytes). Unmapped when the last scope
// closes, so that no memory stays with the process after a conversion.
struct BlockCache
{
  std::mutex Lock;
  int Scopes = 0;
  std::vector<std::pair<std::uintptr_t, std::size_t>> Blocks; // start, length
};

BlockCache& Cache()
{
  static BlockCache cache;
  return cache;
}

void UnmapAll(std::vector<std::pair<std::uintptr_t, std::size_t>>& blocks)
{
  for (const auto& block : blocks)
  {
    munmap(reinterpret_cast<void*>(block.first), block.second);
  }
  blocks.clear();
}

// The start of `length` bytes taken from the cached block of the smallest length that holds
// them, among those of at most `largest` bytes (the rest of it stays cached); 0 when none does,
// the cached blocks then taken out into `unmap` (a null `unmap`: they stay).
std::uintptr_t TakeCached(std::size_t length, std::size_t largest,
  std::vector<std::pair<std::uintptr_t, std::size_t>>* unmap)
{
  BlockCache& cache = Cache();
  std::lock_guard<std::mutex> guard(cache.Lock);
  std::size_t best = cache.Blocks.size();
  for (std::size_t i = 0; i < cache.Blocks.size(); ++i)
  {
    if (cache.Blocks[i].second >= length && cache.Blocks[i].second <= largest &&
      (best == cache.Blocks.size() || cache.Blocks[i].second < cache.Blocks[best].second))
    {
      best = i;
    }
  }
  if (best == cache.Blocks.size())
  {
    if (unmap)
    {
      // (The blocks of a huge page or less stay, for the blocks cut from huge pages.)
      auto small = std::partition(cache.Blocks.begin(), cache.Blocks.end(),
        [](const std::pair<std::uintptr_t, std::size_t>& b) { return b.second <= HugePage; });
      unmap->assign(small, cache.Blocks.end());
      cache.Blocks.erase(small, cache.Blocks.end());
    }
    return 0;
  }
  const std::uintptr_t start = cache.Blocks[best].first;
  if (cache.Blocks[best].second > length)
  {
    cache.Blocks[best].first += length;
    cache.Blocks[best].second -= length;
  }
  else
  {
    cache.Blocks.erase(cache.Blocks.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return start;
}

// A fresh mapping of length bytes (in small pages unless advised otherwise).
std::uintptr_t MapPages(std::size_t length)
{
  void* raw = mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED)
  {
    throw std::bad_alloc();
  }
  return reinterpret_cast<std::uintptr_t>(raw);
}

// A fresh mapping of length bytes that starts on a huge page and is advised for huge pages: a
// huge page more is mapped, then what lies before the first huge page boundary and after the
// block is given back.
std::uintptr_t MapHugePages(std::size_t length)
{
  const std::uintptr_t begin = MapPages(length + HugePage);
  const std::uintptr_t start = (begin + HugePage - 1) & ~(HugePage - 1);
  if (start > begin)
  {
    munmap(reinterpret_cast<void*>(begin), start - begin);
  }
  if (begin + HugePage > start)
  {
    munmap(reinterpret_cast<void*>(start + length), begin + HugePage - start);
  }
#if defined(MADV_HUGEPAGE)
  madvise(reinterpret_cast<void*>(start), length, MADV_HUGEPAGE);
#endif
  return start;
}

// The block of `length` bytes from start (a mapping or part of one) with its header: its data.
void* HeadedBlock(std::uintptr_t start, std::size_t length)
{
  LargeHeader* header = reinterpret_cast<LargeHeader*>(start);
  header->Start = header;
  header->Length = length;
  return DataOf(header);
}

// Keeps the block [start, start + length) for reuse, joined with the cached blocks it touches.
void KeepCached(std::vector<std::pair<std::uintptr_t, std::size_t>>& blocks, std::uintptr_t start,
  std::size_t length)
{
  for (std::size_t i = 0; i < blocks.size();)
  {
    if (blocks[i].first + blocks[i].second == start || start + length == blocks[i].first)
    {
      start = std::min(start, blocks[i].first);
      length += blocks[i].second;
      blocks[i] = blocks.back();
      blocks.pop_back();
    }
    else
    {
      ++i;
    }
  }
  blocks.emplace_back(start, length);
}
#endif
} // namespace

void* AllocateLarge(std::size_t bytes)
{
  const std::size_t total = HeaderBytes + bytes;
#if defined(__linux__)
  static const std::size_t Page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  if (bytes >= SmallReuseAllocationBytes && bytes < LargeAllocationBytes && total > bytes)
  {
    // Inside a scope, cut from a mapping of a huge page's length the cache keeps (see
    // MidSizeAllocationBytes); below MidSizeAllocationBytes only from a block it holds already
    // (see SmallReuseAllocationBytes), else from malloc.
    const std::size_t length = (total + Page - 1) & ~(Page - 1);
    bool inScope = false;
    {
      BlockCache& cache = Cache();
      std::lock_guard<std::mutex> guard(cache.Lock);
      inScope = cache.Scopes > 0;
    }
    // (Never cut from a larger block: a large array could not take it whole any more.)
    std::uintptr_t start = inScope ? TakeCached(length, HugePage, nullptr) : 0;
    if (start == 0 && inScope && bytes >= MidSizeAllocationBytes)
    {
      // In a huge page for a block of an eighth of one or more: a huge page is committed whole
      // when first written, and a small mesh's arrays would take several times their size
      // (Gmsh's 10-thousand-triangle square: 225 bytes per triangle at its peak, 91-110 with
      // small pages; at 100 thousand triangles the huge pages gain a fifth of the time).
      start = length >= HugePage / 8 ? MapHugePages(HugePage) : MapPages(HugePage);
      BlockCache& cache = Cache();
      std::lock_guard<std::mutex> guard(cache.Lock);
      KeepCached(cache.Blocks, start + length, HugePage - length);
    }
    if (start != 0)
    {
      return HeadedBlock(start, length);
    }
  }
  if (bytes >= LargeAllocationBytes && total > bytes)
  {
    std::size_t length = (total + Page - 1) & ~(Page - 1);
    const std::size_t whole = (length + HugePage - 1) & ~(HugePage - 1);
    if (whole - length <= length / 16)
    {
      length = whole;
    }
    std::vector<std::pair<std::uintptr_t, std::size_t>> unmap;
    std::uintptr_t start = TakeCached(length, ~std::size_t(0), &unmap);
    UnmapAll(unmap);
    if (start == 0)
    {
      start = MapHugePages(length);
    }
    return HeadedBlock(start, length);
  }
#endif
  void* data = std::malloc(total);
  if (!data || total < bytes)
  {
    std::free(data);
    throw std::bad_alloc();
  }
  LargeHeader* header = reinterpret_cast<LargeHeader*>(data);
  header->Start = data;
  header->Length = 0;
  return DataOf(header);
}

void FreeLarge(void* data)
{
  if (!data)
  {
    return;
  }
  const LargeHeader* header =
    reinterpret_cast<const LargeHeader*>(static_cast<unsigned char*>(data) - HeaderBytes);
#if defined(__linux__)
  if (header->Length > 0)
  {
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(header->Start);
    const std::size_t length = header->Length;
    {
      BlockCache& cache = Cache();
      std::lock_guard<std::mutex> guard(cache.Lock);
      if (cache.Scopes > 0)
      {
        KeepCached(cache.Blocks, start, length);
        return;
      }
    }
    munmap(header->Start, length);
    return;
  }
#endif
  std::free(header->Start);
}

LargeBlockScope::LargeBlockScope()
{
#if defined(__linux__)
  BlockCache& cache = Cache();
  std::lock_guard<std::mutex> guard(cache.Lock);
  ++cache.Scopes;
#endif
}

LargeBlockScope::~LargeBlockScope()
{
#if defined(__linux__)
  std::vector<std::pair<std::uintptr_t, std::size_t>> blocks;
  {
    BlockCache& cache = Cache();
    std::lock_guard<std::mutex> guard(cache.Lock);
    if (--cache.Scopes == 0)
    {
      blocks.swap(cache.Blocks);
    }
  }
  UnmapAll(blocks);
#endif
}

//------------------------------------------------------------------------------
void ReleaseFreePages(std::size_t atLeast)
{
#if defined(__GLIBC__) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 33)
  if (mallinfo2().fordblks >= atLeast)
  {
    malloc_trim(0);
  }
#else
  (void)atLeast;
#endif
}

//------------------------------------------------------------------------------
IdBuffer::IdBuffer(IdBuffer&& other) noexcept
  : Data(other.Data)
  , Size(other.Size)
  , Capacity(other.Capacity)
{
  other.Data = nullptr;
  other.Size = other.Capacity = 0;
}

IdBuffer& IdBuffer::operator=(IdBuffer&& other) noexcept
{
  if (this != &other)
  {
    FreeLarge(this->Data);
    this->Data = other.Data;
    this->Size = other.Size;
    this->Capacity = other.Capacity;
    other.Data = nullptr;
    other.Size = other.Capacity = 0;
  }
  return *this;
}

IdBuffer::~IdBuffer()
{
  FreeLarge(this->Data);
}

void IdBuffer::Grow(size_t capacity, bool filling)
{
  if (capacity <= this->Capacity)
  {
    return;
  }
  vtkIdType* grown = static_cast<vtkIdType*>(AllocateLarge(capacity * sizeof(vtkIdType)));
  std::copy(this->Data, this->Data + this->Size, grown);
  FreeLarge(this->Data);
  this->Data = grown;
  // Only room that will be written is mapped now: a doubling's spare half may never be. (The
  // huge pages are AllocateLarge's.)
  if (filling)
  {
    PrepareForWriting(this->Data + this->Size, (capacity - this->Size) * sizeof(vtkIdType));
  }
  this->Capacity = capacity;
}

vtkIdType* IdBuffer::release()
{
  vtkIdType* data = this->Data;
  this->Data = nullptr;
  this->Size = this->Capacity = 0;
  return data;
}

} // namespace tritoquad
