// SPDX-License-Identifier: Apache-2.0
// The memory cap of the table builders (MediumLut::build, PointLightTable): a table whose storage
// would exceed half the machine's physical memory is refused before anything is allocated or
// computed, with the estimate in the one-line message.  (Half: the table is copied at least once on
// its way out — into a file encoder, a GPU staging buffer, a numpy array — and the machine has other
// work; beyond it a build would swap for hours or be killed instead of failing with a message.)
#ifndef MEDIA_MEMORY_LIMIT_H
#define MEDIA_MEMORY_LIMIT_H

#include <cstdio>
#include <string>
#include <string_view>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

#include "errors.h"

namespace media {

// The machine's physical memory in bytes; 0 where it cannot be told.
inline double physical_memory_bytes() {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return double(pages) * double(page);
#endif
  return 0.0;
}

// "3.0 GiB" (three significant figures, binary units).
inline std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 5) bytes /= 1024.0, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %s", bytes, units[u]);
  return buf;
}

// Refuses (ValidationError naming `field` = `value`) a table of `bytes` that exceeds half the
// physical memory; `what` says what the bytes are made of ("3 layers x 1 term x 4096x4096 texels").
inline void require_table_memory(std::string_view field, std::string_view value, double bytes, std::string_view what) {
  const double physical = physical_memory_bytes();
  if (physical > 0.0 && bytes > 0.5 * physical) {
    fail(field, value,
         "needs " + format_bytes(bytes) + " (" + std::string(what) + "), more than half the physical memory (" +
             format_bytes(physical) + ")");
  }
}

}  // namespace media

#endif  // MEDIA_MEMORY_LIMIT_H
