#include "tqMemory.h"

#include <cstdint>
#include <cstdlib>
#include <new>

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
void* AllocateForWriting(std::size_t bytes)
{
  void* data = nullptr;
#if defined(__linux__)
  if (bytes >= HugePage)
  {
    // Its whole huge pages advised; the last part of one stays in small pages, so that the
    // process holds no more than was asked for.
    if (posix_memalign(&data, HugePage, bytes) != 0)
    {
      data = nullptr;
    }
#if defined(MADV_HUGEPAGE)
    if (data)
    {
      madvise(data, bytes & ~(HugePage - 1), MADV_HUGEPAGE);
    }
#endif
  }
  else
#endif
  {
    data = std::malloc(bytes > 0 ? bytes : 1);
  }
  if (!data)
  {
    throw std::bad_alloc();
  }
  PrepareForWriting(data, bytes);
  return data;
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
    std::free(this->Data);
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
  std::free(this->Data);
}

void IdBuffer::Grow(size_t capacity, bool filling)
{
  if (capacity <= this->Capacity)
  {
    return;
  }
  void* grown = std::realloc(this->Data, capacity * sizeof(vtkIdType));
  if (!grown)
  {
    throw std::bad_alloc();
  }
  this->Data = static_cast<vtkIdType*>(grown);
  // Only room that will be written is mapped now: a doubling's spare half may never be.
  vtkIdType* room = this->Data + this->Size;
  const size_t bytes = (capacity - this->Size) * sizeof(vtkIdType);
  if (filling)
  {
    PrepareForWriting(room, bytes);
  }
  else
  {
    AdviseHugePages(room, bytes);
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
