// SPDX-License-Identifier: Apache-2.0
// Harness of the complete programs in the Markdown files (a ```cpp block with int main() and no
// harness comment): each block's main() becomes snippet_N::run(), and this main runs them all in
// turn, failing with the first that returns non-zero or throws.
#ifndef POLYVOL_TESTS_DOCS_HARNESS_PROGRAM_H
#define POLYVOL_TESTS_DOCS_HARNESS_PROGRAM_H

#include <cstdio>
#include <exception>
#include <initializer_list>

struct Snippet {
  const char* where;  // file:line of the block's fence
  int (*run)();
};

inline int polyvol_harness_main(std::initializer_list<Snippet> snippets) {
  for (const Snippet& s : snippets) {
    int rc = 1;
    try {
      rc = s.run();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: threw: %s\n", s.where, e.what());
    }
    std::printf("%s: %s (returned %d)\n", s.where, rc == 0 ? "ok" : "FAILED", rc);
    if (rc != 0) return 1;
  }
  return 0;
}

#endif  // POLYVOL_TESTS_DOCS_HARNESS_PROGRAM_H
